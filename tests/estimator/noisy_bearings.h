#pragma once
// Seeded noisy bearings for estimator Monte Carlo tests, mirroring
// harness/sources/src/sensor_simulator.cpp: per frame the measured position is the
// truth + N(0, diag(sigma_n, sigma_e, sigma_d)^2), the yaw the truth + bias
// + N(0, sigma_yaw^2), pitch and roll the truth + N(0, sigma^2); each point
// in view (decided at the truth pose) gets its exact normalised image
// coordinates + N(0, sigma_image^2). All points seen in a frame share that
// frame's pose noise. The draws come from geoloc::Random, the generator of
// the harness and the renderer, so a seed gives the same bearings with any
// standard library.
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/random/random.h"
#include "synthetic_geometry.h"

namespace geoloc::test {

struct NoisyObservations {
  // bearings[j]: the bearings of point j; frame[j][i]: the frame index of bearings[j][i].
  std::vector<std::vector<estimator::Bearing>> bearings;
  std::vector<std::vector<int>> frame;
};

inline NoisyObservations SimulateBearings(const std::vector<TruthFrame>& frames,
                                          const Eigen::Matrix3d& R_body_from_camera,
                                          const std::vector<Eigen::Vector3d>& points,
                                          double yaw_bias_rad,
                                          const estimator::MeasurementNoise& noise, Random& rng,
                                          double half_fov_rad = 15.0 * M_PI / 180) {
  NoisyObservations out;
  out.bearings.resize(points.size());
  out.frame.resize(points.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const TruthFrame& f = frames[k];
    estimator::NavMeasurement nav;
    nav.time_s = f.time_s;
    const double dn = noise.sigma_north_m * rng.Gaussian(),
                 de = noise.sigma_east_m * rng.Gaussian(), dd = noise.sigma_down_m * rng.Gaussian();
    const double dyaw = noise.sigma_yaw_rad * rng.Gaussian(),
                 dpitch = noise.sigma_pitch_rad * rng.Gaussian(),
                 droll = noise.sigma_roll_rad * rng.Gaussian();
    nav.p_in_nav = f.p_in_nav + Eigen::Vector3d(dn, de, dd);
    nav.attitude.yaw_rad = geometry::WrapAngle(f.attitude.yaw_rad + yaw_bias_rad + dyaw);
    nav.attitude.pitch_rad = f.attitude.pitch_rad + dpitch;
    nav.attitude.roll_rad = f.attitude.roll_rad + droll;
    for (size_t j = 0; j < points.size(); ++j) {
      const double gx = noise.sigma_image_x * rng.Gaussian(),
                   gy = noise.sigma_image_y * rng.Gaussian();
      Eigen::Vector2d xy;
      if (!Observe(f, R_body_from_camera, points[j], half_fov_rad, &xy)) continue;
      estimator::Bearing b;
      b.nav = nav;
      b.xy_image = xy + Eigen::Vector2d(gx, gy);
      out.bearings[j].push_back(b);
      out.frame[j].push_back(static_cast<int>(k));
    }
  }
  return out;
}

// The truth poses (yaw without the bias) of the frames that see `point`.
inline std::vector<estimator::NavMeasurement> TruePosesSeeing(
    const std::vector<TruthFrame>& frames, const Eigen::Matrix3d& R_body_from_camera,
    const Eigen::Vector3d& point, double half_fov_rad = 15.0 * M_PI / 180) {
  std::vector<estimator::NavMeasurement> out;
  for (const TruthFrame& f : frames) {
    Eigen::Vector2d xy;
    if (!Observe(f, R_body_from_camera, point, half_fov_rad, &xy)) continue;
    estimator::NavMeasurement nav;
    nav.time_s = f.time_s;
    nav.p_in_nav = f.p_in_nav;
    nav.attitude = f.attitude;
    out.push_back(nav);
  }
  return out;
}

}  // namespace geoloc::test
