#pragma once
// What the pipeline sees of one camera frame, wherever the frame came from:
// the truth (kept for scoring only), the measured navigation state, and the
// GOI's and the target's image positions. Sources: synthetic (analytic
// projection plus pixel noise) or rendered (render, then detect). The
// estimation stage does not know which.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {

struct PointSighting {
  bool in_view = false;                                // truth: the point projects inside the image
  Eigen::Vector2d truth_px = Eigen::Vector2d::Zero();  // analytic pixel (OpenCV), if in view
  bool detected = false;                               // a measurement exists
  Eigen::Vector2d measured_px = Eigen::Vector2d::Zero();  // detected pixel (distorted, OpenCV)
  // Why there is no measurement: "out_of_view", "not_detected",
  // "partly_out_of_view", "wrong_id", "high_hamming", ... ("" when detected).
  std::string failure;
  // The tag's four corners, OpenCV pixels: analytic (`truth_corners`, rendered
  // frames, when all four are in front of the camera, in the image or not)
  // and as the detector found them (`detected_corners`, rendered and recorded
  // frames, when detected). report.html draws them; nothing estimates from them.
  bool truth_corners = false;
  std::array<Eigen::Vector2d, 4> truth_corners_px{};
  bool detected_corners = false;
  std::array<Eigen::Vector2d, 4> detected_corners_px{};
};

struct FrameObservation {
  int frame_index = 0;
  double time_s = 0.0;
  scenes::TruthPose truth;        // scoring only; never reaches an estimator
  estimator::NavMeasurement nav;  // measured, interpolated to time_s
  // A gimbal's angles (camera.mount: gimbal; unset for a fixed mount): the
  // true ones (scoring, the truth camera pose) and the reported ones, which
  // the bearings' R_body_from_camera is built from (docs/conventions.md).
  std::optional<scenes::GimbalAngles> gimbal_truth;
  std::optional<scenes::GimbalAngles> gimbal_reported;
  PointSighting goi;
  PointSighting target;  // the primary target (scenario.target)
  // scenario.other_targets[j], in order (secondary and decoy targets): where
  // a moving one projects at this frame's time.
  std::vector<PointSighting> other_targets;
};

class ObservationSource {
 public:
  virtual ~ObservationSource() = default;
  virtual int frame_count() const = 0;
  // Frames are observed in increasing index order, each once.
  virtual FrameObservation Observe(int frame_index) = 0;
};

// Camera frames flown by a scenario: scenes::FrameCount and FrameTime
// (scenes/camera_pose.h), the one frame timing of every source.

}  // namespace geoloc::harness
