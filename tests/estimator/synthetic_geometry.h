#pragma once
// Exact (noise-free) bearings for estimator tests, built from the
// conventions directly: the truth is known in closed form.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/geometry/rotation.h"

namespace geoloc::test {

struct TruthFrame {
  double time_s;
  Eigen::Vector3d p_in_nav;
  geometry::Attitude attitude;  // truth
};

// Exact normalised image coordinates of `p_in_nav` seen from `frame`.
inline bool Observe(const TruthFrame& frame, const Eigen::Matrix3d& R_body_from_camera,
                    const Eigen::Vector3d& p_in_nav, double half_fov_rad, Eigen::Vector2d* xy) {
  const Eigen::Matrix3d R_nav_from_camera =
      geometry::RotationNavFromBody(frame.attitude) * R_body_from_camera;
  const Eigen::Vector3d c = R_nav_from_camera.transpose() * (p_in_nav - frame.p_in_nav);
  if (c.z() <= 0) return false;
  *xy = c.head<2>() / c.z();
  return std::abs(xy->x()) <= std::tan(half_fov_rad) && std::abs(xy->y()) <= std::tan(half_fov_rad);
}

// Bearings of `goi` from each frame that sees it, with the measured yaw
// carrying `yaw_bias_rad` and nothing else wrong.
inline std::vector<estimator::Bearing> ExactBearings(const std::vector<TruthFrame>& frames,
                                                     const Eigen::Matrix3d& R_body_from_camera,
                                                     const Eigen::Vector3d& goi,
                                                     double yaw_bias_rad,
                                                     double half_fov_rad = 15.0 * M_PI / 180) {
  std::vector<estimator::Bearing> out;
  for (const TruthFrame& f : frames) {
    Eigen::Vector2d xy;
    if (!Observe(f, R_body_from_camera, goi, half_fov_rad, &xy)) continue;
    estimator::Bearing b;
    b.nav.time_s = f.time_s;
    b.nav.p_in_nav = f.p_in_nav;
    b.nav.attitude = f.attitude;
    b.nav.attitude.yaw_rad += yaw_bias_rad;
    b.xy_image = xy;
    out.push_back(b);
  }
  return out;
}

// Paper Section IV: 45 m altitude, 3.44 m/s, 4 Hz.
inline std::vector<TruthFrame> OverflightFrames(double altitude_m = 45.0) {
  std::vector<TruthFrame> frames;
  for (int k = 0; k * 3.44 / 4.0 <= 115.0; ++k) {
    const double t = k / 4.0;
    frames.push_back({t, {-100.0 + 3.44 * t, 0.0, -altitude_m}, {0.0, 0.0, 0.0}});
  }
  return frames;
}

inline std::vector<TruthFrame> LoiterFrames(double altitude_m = 45.0, double radius_m = 73.0) {
  std::vector<TruthFrame> frames;
  const double rate = 3.44 / radius_m;  // rad/s
  for (int k = 0; k / 4.0 * rate <= 1.5 * M_PI; ++k) {
    const double t = k / 4.0;
    const double alpha = 1.5 * M_PI + rate * t;  // start west, clockwise
    frames.push_back({t,
                      {radius_m * std::cos(alpha), radius_m * std::sin(alpha), -altitude_m},
                      {geometry::WrapAngle(alpha + M_PI / 2), 0.0, 0.0}});
  }
  return frames;
}

inline estimator::MeasurementNoise PaperNoise() {
  estimator::MeasurementNoise n;
  n.sigma_north_m = n.sigma_east_m = 0.6;
  n.sigma_down_m = 1.5;
  n.sigma_image_x = n.sigma_image_y = 1.0 / 1910.0;
  n.sigma_pitch_rad = n.sigma_roll_rad = n.sigma_yaw_rad = 5.0 * M_PI / 180;
  return n;
}

}  // namespace geoloc::test
