#include "geoloc/harness/synthetic_source.h"

#include <cmath>

#include "geoloc/harness/estimator_config.h"
#include "geoloc/scenes/camera_pose.h"

namespace geoloc::harness {

std::optional<Eigen::Vector2d> ProjectAtTruth(const scenes::CameraModel& camera,
                                              const Eigen::Matrix3d& R_body_from_camera,
                                              const scenes::TruthPose& pose,
                                              const Eigen::Vector3d& p_in_nav) {
  auto pixel =
      scenes::ProjectFromNav(camera, scenes::NavFromCamera(pose, R_body_from_camera), p_in_nav);
  if (!pixel || !camera.InImage(*pixel)) return std::nullopt;
  return pixel;
}

SyntheticObservationSource::SyntheticObservationSource(const scenes::Scenario& scenario,
                                                       std::uint64_t seed, std::uint64_t run_index)
    : scenario_(scenario),
      trajectory_(scenario.flight),
      camera_(scenario.camera.intrinsics),
      R_body_from_camera_(scenes::BodyFromCamera(scenario.camera)),
      nav_(SimulateNavigation(trajectory_, scenario.sensors, seed, run_index)),
      pixel_noise_(scenario.sensors.sigma_px, seed, run_index),
      frame_count_(scenes::FrameCount(scenario)) {}

FrameObservation SyntheticObservationSource::Observe(int k) {
  FrameObservation f;
  f.frame_index = k;
  f.time_s = scenes::FrameTime(scenario_, k);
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
