#pragma once
// Synthetic observations: the GOI and the target projected through the
// camera model at the truth pose, plus N(0, sigma_px^2) pixel noise; the
// navigation state from the sensor simulator. No rendering, no detector.
#include <cstdint>
#include <optional>
#include <vector>

#include "geoloc/harness/sources/observation.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"

namespace geoloc::harness {

class SyntheticObservationSource : public ObservationSource {
 public:
  SyntheticObservationSource(const scenes::Scenario& scenario, std::uint64_t seed,
                             std::uint64_t run_index);
  int frame_count() const override { return frame_count_; }
  FrameObservation Observe(int frame_index) override;

 private:
  const scenes::Scenario& scenario_;
  scenes::Trajectory trajectory_;
  scenes::GimbalTrack gimbal_track_;  // a gimbal's true angles (camera_pose.h)
  scenes::CameraModel camera_;
  std::uint64_t seed_ = 0, run_index_ = 0;  // the gimbal report's noise keys
  NavTimeline nav_;
  PixelNoise pixel_noise_;
  int frame_count_ = 0;
  std::vector<scenes::TruthPose> truth_;            // per frame
  std::vector<scenes::GimbalAngles> gimbal_truth_;  // per frame, camera.mount: gimbal only
  // Per frame, the GOI's, the target's, then each other target's truth
  // pixel (points_per_frame_ a frame); empty out of view.
  std::vector<std::optional<Eigen::Vector2d>> truth_px_;
  std::size_t points_per_frame_ = 2;
  std::vector<PixelNoise> other_noise_;  // per other target, its own stream
};

// The analytic pixel of `p_in_nav` seen from a truth pose (OpenCV
// convention, distortion included); empty when behind or outside the image.
std::optional<Eigen::Vector2d> ProjectAtTruth(const scenes::CameraModel& camera,
                                              const Eigen::Matrix3d& R_body_from_camera,
                                              const scenes::TruthPose& pose,
                                              const Eigen::Vector3d& p_in_nav);

}  // namespace geoloc::harness
