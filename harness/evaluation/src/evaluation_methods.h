#pragma once
// The estimation methods of one run (evaluation.h), for evaluation.cpp's
// EstimateAndScore and ScoreTargets: each method's result for one target,
// the paper's and the joint calibration, and the failures in the words of
// `geoloc scenario check`. Private to the evaluation module.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/scenes/message_number.h"

namespace geoloc::harness::evaluation_internal {

// A number in a message, to 10 significant digits.
inline std::string Num(double value) { return scenes::MessageNumber(value, 10); }

// A run's failures in the words of `geoloc scenario check`
// (feasibility.h): the analysis runs on the first failure that needs it,
// and only where the truth camera pose is known (not for a recorded
// dataset). It is judged for the rendered mode when a frame had the GOI or
// the target in view but not detected (the synthetic mode measures every
// point in view).
class FailureWords {
 public:
  FailureWords(const scenes::Scenario& scenario, const Observations& obs)
      : scenario_(scenario), obs_(obs) {}

  // Why the GOI gave fewer than 2 bearings.
  std::string GoiShortfall() {
    int in_view = 0;
    for (const FrameObservation& f : obs_.frames) in_view += f.goi.in_view ? 1 : 0;
    const std::string detected = std::to_string(obs_.goi_bearings.size());
    if (!obs_.truth_known.camera_pose) {
      return "the GOI is detected in " + detected + " frames; the calibration needs at least 2";
    }
    if (const FeasibilityWarning* w = Warning("goi")) return w->message;
    return "the GOI is in view in " + std::to_string(in_view) + " frames, detected in " + detected +
           "; the calibration needs at least 2";
  }

  // Why the shot frame has no measurement of the target.
  std::string MissingShot() {
    const int shot = ShotFrame(scenario_, scenario_.target.shot_time_s);
    std::string m = "the target is not detected at the shot frame " + std::to_string(shot) +
                    " (t = " + Num(obs_.target_shot_time_s) +
                    " s; target.shot_time_s snaps to the nearest frame)";
    const FeasibilityWarning* w = obs_.truth_known.camera_pose ? Warning("target") : nullptr;
    return w ? w->message : m + "; move target.shot_time_s to a frame that sees it";
  }

 private:
  const FeasibilityWarning* Warning(const std::string& subject) {
    if (!report_) {
      bool rendered = false;
      for (const FrameObservation& f : obs_.frames) {
        rendered = rendered || (f.goi.in_view && !f.goi.detected) ||
                   (f.target.in_view && !f.target.detected);
      }
      report_ = AnalyzeFeasibility(scenario_, rendered && scenario_.has_world);
    }
    for (const FeasibilityWarning& w : report_->warnings) {
      if (w.fatal && w.subject == subject) return &w;
    }
    return nullptr;
  }

  const scenes::Scenario& scenario_;
  const Observations& obs_;
  std::optional<FeasibilityReport> report_;
};

// One target as the methods see it: the primary (from Observations'
// target fields) or one of scenario.other_targets.
struct TargetView {
  const scenes::TargetSpec* spec = nullptr;
  bool in_view_at_shot = false;
  const estimator::Bearing* shot = nullptr;                   // when in_view_at_shot
  const std::vector<estimator::Bearing>* bearings = nullptr;  // every frame it is detected
  Eigen::Vector3d truth_at_shot = Eigen::Vector3d::Zero();    // PositionAt the shot frame's time
  std::function<std::string()> missing_shot;                  // why there is no shot bearing
};

// The primary target as the methods see it (Observations' target fields);
// `words` says why its shot is missing, and must outlive the view.
TargetView PrimaryView(const scenes::Scenario& scenario, const Observations& obs,
                       FailureWords& words);

// scenario.other_targets[j] as the methods see it (obs.other_targets[j]).
TargetView OtherView(const scenes::Scenario& scenario, const Observations& obs, std::size_t j);

// The paper's calibration on the GOI (Sec. III), or why there is none.
MethodResult PaperCalibration(const scenes::Scenario& scenario, const Observations& obs,
                              const Eigen::Matrix3d& R_body_from_camera,
                              estimator::CalibrationResult* calibration, FailureWords& words);

// Beyond the paper: the joint ML calibration from the paper's start, shared
// by every target (JointCalibrationState), then per target the single shot
// with it ("joint") and the target fused over every frame that sees it
// with a robust loss ("joint_fused").
JointCalibrationState JointCalibrate(const scenes::Scenario& scenario, const Observations& obs,
                                     const Eigen::Matrix3d& R_body_from_camera,
                                     const estimator::CalibrationResult& paper,
                                     const MethodResult& paper_result,
                                     const JointMethodOptions& options);

// Every selected method for one target, in EstimatorSpec::AllMethods' order.
std::vector<MethodResult> MethodsForTarget(const scenes::Scenario& scenario, const TargetView& t,
                                           const Eigen::Matrix3d& R_body_from_camera,
                                           const estimator::CalibrationResult& paper,
                                           const MethodResult& paper_calibrated,
                                           const JointCalibrationState& joint,
                                           const JointMethodOptions& options,
                                           bool truth_camera_pose);

}  // namespace geoloc::harness::evaluation_internal
