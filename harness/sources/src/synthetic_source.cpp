#include "geoloc/harness/sources/synthetic_source.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geoloc/harness/sources/estimator_config.h"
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
      gimbal_track_(scenario),
      camera_(scenario.camera.intrinsics),
      seed_(seed),
      run_index_(run_index),
      nav_(SimulateNavigation(trajectory_, scenario.sensors, seed, run_index)),
      pixel_noise_(scenario.sensors.sigma_px, seed, run_index),
      frame_count_(scenes::FrameCount(scenario)) {
  // Every frame's truth pose and its pixels of the GOI and the target up
  // front, all points in one projection call: per point, the call's set-up
  // cost more than the projection. The pixels are Project's,
  // bit for bit, and the noise is still drawn frame by frame in Observe.
  truth_.reserve(frame_count_);
  points_per_frame_ = 2 + scenario.other_targets.size();
  for (std::size_t j = 0; j < scenario.other_targets.size(); ++j) {
    other_noise_.emplace_back(
        scenario.sensors.sigma_px, seed, run_index,
        static_cast<NoiseStream>(static_cast<std::uint64_t>(NoiseStream::kOtherTarget0) + j));
  }
  std::vector<Eigen::Vector3d> p_in_camera;
  p_in_camera.reserve(points_per_frame_ * static_cast<std::size_t>(frame_count_));
  for (int k = 0; k < frame_count_; ++k) {
    truth_.push_back(trajectory_.At(scenes::FrameTime(scenario_, k)));
    if (scenario_.camera.mount == scenes::CameraMountKind::kGimbal) {
      gimbal_truth_.push_back(gimbal_track_.At(truth_.back()));
    }
    const geometry::Rigid3d nav_from_camera = scenes::NavFromCamera(
        truth_.back(), scenes::TrueBodyFromCamera(scenario_, gimbal_track_, truth_.back()));
    p_in_camera.push_back(nav_from_camera.InverseApply(scenario_.goi.p_in_nav));
    const double t_s = scenes::FrameTime(scenario_, k);
    p_in_camera.push_back(nav_from_camera.InverseApply(scenario_.target.PositionAt(t_s)));
    for (const scenes::TargetSpec& other : scenario_.other_targets) {
      p_in_camera.push_back(nav_from_camera.InverseApply(other.PositionAt(t_s)));
    }
  }
  truth_px_ = camera_.ProjectAll(p_in_camera);
  for (std::optional<Eigen::Vector2d>& px : truth_px_) {
    if (px && !camera_.InImage(*px)) px.reset();  // ProjectAtTruth's test
  }
}

FrameObservation SyntheticObservationSource::Observe(int k) {
  if (k < 0 || k >= frame_count_) {
    throw std::out_of_range("SyntheticObservationSource::Observe: frame " + std::to_string(k) +
                            " of " + std::to_string(frame_count_));
  }
  FrameObservation f;
  f.frame_index = k;
  f.time_s = scenes::FrameTime(scenario_, k);
  f.truth = truth_[k];
  f.nav = nav_.At(f.time_s);
  if (!gimbal_truth_.empty()) {
    f.gimbal_truth = gimbal_truth_[k];
    f.gimbal_reported = ReportedGimbalAngles(scenario_.camera.gimbal.report, gimbal_truth_[k],
                                             seed_, run_index_, k);
  }
  // Both draws happen every frame, in view or not (determinism contract).
  const Eigen::Vector2d goi_noise = pixel_noise_.Draw();
  const Eigen::Vector2d target_noise = pixel_noise_.Draw();
  auto sight = [&](const std::optional<Eigen::Vector2d>& px, const Eigen::Vector2d& noise) {
    PointSighting s;
    if (px) {
      s.in_view = s.detected = true;
      s.truth_px = *px;
      s.measured_px = *px + noise;
    } else {
      s.failure = "out_of_view";
    }
    return s;
  };
  const std::size_t first = points_per_frame_ * static_cast<std::size_t>(k);
  f.goi = sight(truth_px_[first], goi_noise);
  f.target = sight(truth_px_[first + 1], target_noise);
  for (std::size_t j = 0; j < other_noise_.size(); ++j) {
    f.other_targets.push_back(sight(truth_px_[first + 2 + j], other_noise_[j].Draw()));
  }
  return f;
}

}  // namespace geoloc::harness
