#pragma once
// What the feasibility analysis's counting (feasibility.cpp: each object's
// frames over the true flight, the stereo pairs) hands its words
// (feasibility_warnings.cpp: the warnings, each saying what to change).
// Private to the evaluation module.
#include <Eigen/Core>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/message_number.h"

namespace geoloc::harness::feasibility_internal {

inline std::string Num(double value, int precision = 4) {
  return scenes::MessageNumber(value, precision);
}

// `value` in fixed notation with `decimals` decimals.
inline std::string Fixed(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

// The camera at every frame of the flight, and what it needs to project.
struct Flight {
  const scenes::Scenario& scenario;
  scenes::CameraModel camera;
  // The fixed mount; for a gimbal a placeholder, the mount is per frame.
  Eigen::Matrix3d R_body_from_camera;
  std::vector<scenes::TruthPose> poses;
  std::vector<geometry::Rigid3d> nav_from_camera;
  std::vector<Eigen::Matrix3d> gimbal_body_from_camera;  // per frame, gimbal only (true angles)
  std::vector<scenes::GimbalAngles> gimbal_angles;       // per frame, gimbal only: the true ones
};

// The frames that would measure each object (the synthetic source's
// projections, or in the rendered mode the frames its tag is usable in), and
// the world.tags indices of the GOI's and the target's tags (-1: none).
struct MeasuredFrames {
  std::vector<int> goi, target;
  std::vector<std::vector<int>> other_targets;  // by scenario.other_targets index
  int goi_tag = -1, target_tag = -1;
};

// Adds a warning to `r` (fatal: an error, the scenario cannot work).
struct Warner {
  FeasibilityReport& r;
  void operator()(bool fatal, const std::string& subject, const std::string& message) const {
    r.warnings.push_back({fatal, subject, message});
  }
};

// The warnings, in the order AnalyzeFeasibility adds them to r.warnings;
// each reads the counts already in `r` and `m`.

// The GOI never in view, never detected (no tag, too small) or in too few
// frames for the calibration (eqs (9)-(14)): fatal.
void WarnGoi(const Flight& f, const MeasuredFrames& m, bool rendered,
             const FeasibilityOptions& options, FeasibilityReport& r);
// The target never in view or not at the shot frame (the single shot needs
// it there): fatal. `point_terrain`: the terrain that hides the GOI and the
// target (null in the synthetic mode).
void WarnTarget(const Flight& f, const MeasuredFrames& m, const scenes::Terrain* point_terrain,
                bool rendered, FeasibilityReport& r);
// A secondary target never measured or not at its shot frame: not fatal.
void WarnSecondaryTargets(const Flight& f, const MeasuredFrames& m, bool rendered,
                          FeasibilityReport& r);
// The GOI or the target hidden by terrain in some frames, where no fatal
// warning names it already.
void WarnPartlyHidden(const Flight& f, FeasibilityReport& r);
// r.gimbal_lag over half the field of view in some frames.
void WarnGimbalLag(const scenes::Scenario& s, FeasibilityReport& r);
// Rendered mode: the GOI's and the target's tags under the guide size, and
// clutter tags too small to be detected.
void WarnTagSizes(const scenes::Scenario& s, const MeasuredFrames& m, FeasibilityReport& r);

}  // namespace geoloc::harness::feasibility_internal
