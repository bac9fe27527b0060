#include "geoloc/harness/synthetic_source.h"

#include <cmath>

#include "geoloc/estimator/rotation.h"
#include "geoloc/harness/estimator_config.h"

namespace geoloc::harness {

int FrameCount(const scenes::Scenario& s) {
  const double duration = scenes::Trajectory(s.flight).duration_s();
  return static_cast<int>(std::floor(duration * s.camera.frame_rate_hz + 1e-9)) + 1;
}

double FrameTime(const scenes::Scenario& s, int k) { return k / s.camera.frame_rate_hz; }

std::optional<Eigen::Vector2d> ProjectAtTruth(const scenes::CameraModel& camera,
                                              const Eigen::Matrix3d& R_body_from_camera,
                                              const scenes::TruthPose& pose,
                                              const Eigen::Vector3d& p_in_nav) {
  const Eigen::Matrix3d R_nav_from_camera =
      estimator::RotationNavFromBody(AttitudeOf(pose)) * R_body_from_camera;
  const Eigen::Vector3d p_in_camera = R_nav_from_camera.transpose() * (p_in_nav - pose.p_in_nav);
  auto pixel = camera.Project(p_in_camera);
  if (!pixel || !camera.InImage(*pixel)) return std::nullopt;
  return pixel;
}

SyntheticObservationSource::SyntheticObservationSource(const scenes::Scenario& scenario,
                                                       std::uint64_t seed, std::uint64_t run_index)
    : scenario_(scenario),
      trajectory_(scenario.flight),
      camera_(scenario.camera.intrinsics),
      R_body_from_camera_(BodyFromCameraFor(scenario)),
      nav_(SimulateNavigation(trajectory_, scenario.sensors, seed, run_index)),
      pixel_noise_(scenario.sensors.sigma_px, seed, run_index),
      frame_count_(FrameCount(scenario)) {}

FrameObservation SyntheticObservationSource::Observe(int k) {
  FrameObservation f;
  f.frame_index = k;
  f.time_s = FrameTime(scenario_, k);
  f.truth = trajectory_.At(f.time_s);
  f.nav = nav_.At(f.time_s);
  // Both draws happen every frame, in view or not (determinism contract).
  const Eigen::Vector2d goi_noise = pixel_noise_.Draw();
  const Eigen::Vector2d target_noise = pixel_noise_.Draw();
  auto sight = [&](const Eigen::Vector3d& p, const Eigen::Vector2d& noise) {
    PointSighting s;
    if (auto px = ProjectAtTruth(camera_, R_body_from_camera_, f.truth, p)) {
      s.in_view = s.detected = true;
      s.truth_px = *px;
      s.measured_px = *px + noise;
    } else {
      s.failure = "out_of_view";
    }
    return s;
  };
  f.goi = sight(scenario_.goi.p_in_nav, goi_noise);
  f.target = sight(scenario_.target.p_in_nav, target_noise);
  return f;
}

}  // namespace geoloc::harness
