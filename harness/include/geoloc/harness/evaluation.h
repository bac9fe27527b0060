#pragma once
// One run of the pipeline after the frames: gather the bearings of the GOI
// and the target from any ObservationSource, let every estimator locate the
// target, and score each against the truth. RunSynthetic does it with the
// synthetic source (analytic projection and noise, no rendering).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/calibration.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/target_fusion.h"
#include "geoloc/harness/observation.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// What a run knows of the truth. A simulated flight knows all of it; a
// recorded dataset (`geoloc estimate`) knows no camera pose, and the GOI and
// target, the yaw bias and h only as far as its truth: gives them. Unknown
// truth is not scored: the outputs leave its errors out.
struct TruthKnown {
  bool camera_pose = true;  // the analytic pixels (detections.csv in_view, truth_*_px)
  bool points = true;       // the GOI's and the target's positions (target errors)
  bool yaw_bias = true;     // delta psi (yaw_bias_error_deg)
  bool h = true;            // h (h_error_m)
};

// The bearings and truth of one run, before any estimation.
struct Observations {
  std::vector<FrameObservation> frames;             // every frame, in order
  std::vector<estimator::Bearing> goi_bearings;     // every frame with the GOI in view
  std::vector<estimator::Bearing> target_bearings;  // every frame with the target in view
  int frames_flown = 0;                             // camera frames flown
  bool target_in_view = false;                      // at the shot frame
  estimator::Bearing target_bearing;                // at the shot frame
  double target_shot_time_s = 0.0;                  // frame time nearest to target.shot_time_s
  TruthKnown truth_known;                           // what the scoring may use
};

// Observes every frame of `source` and undistorts the sightings into bearings.
// `on_frame`, if set, is called after each frame (progress, saving frames).
Observations CollectObservations(
    const scenes::Scenario& scenario, ObservationSource& source,
    const std::function<void(const FrameObservation&)>& on_frame = nullptr);
// The same for any frame timing: `shot_frame` is the single-shot frame's
// index (the scenario's is the frame nearest target.shot_time_s).
Observations CollectObservations(
    const scenes::CameraIntrinsics& camera, int shot_frame, ObservationSource& source,
    const std::function<void(const FrameObservation&)>& on_frame = nullptr);

// What one estimator made of one run, scored against the truth.
struct MethodResult {
  std::string name;         // "usual", "paper", ...: the JSON block and table it feeds
  bool calibrates = false;  // estimates delta psi and h (Tables IV-V), or not (Table II)
  bool ok = false;
  std::string reason;   // snake_case failure cause ("" when ok)
  std::string message;  // human-readable failure, or why a success is `capped`
  // ok, but from a least-squares solve stopped at its iteration cap
  // (estimator::Status::kIterationLimit): the estimate is scored and counted
  // as a success, and Monte Carlo counts these apart. Only the joint methods
  // solve iteratively; for the others it is always false.
  bool capped = false;
  Eigen::Vector3d target_in_nav = Eigen::Vector3d::Zero();       // the estimate, NED metres
  Eigen::Vector3d target_error_ned_m = Eigen::Vector3d::Zero();  // estimate - truth
  double h_m = 0.0;           // h hat, paper sign (calibrating methods)
  double yaw_bias_deg = 0.0;  // delta psi hat (calibrating methods)
  // Normalised estimation error squared of the method's own covariance
  // (nees_dof = 0: the method reports none). joint: [GOI, delta psi], 4 dof;
  // joint_fused: the target, 3 dof.
  double nees = 0.0;
  int nees_dof = 0;
  // The method's own covariance of its target estimate, NED m^2, when it
  // reports one (joint_fused; the single shots report none). The run's map
  // exports draw its error ellipse and CE90/LE90 from it (geo_exports.h).
  bool has_covariance = false;
  Eigen::Matrix3d target_covariance_ned_m2 = Eigen::Matrix3d::Zero();
  double h_error_m = 0.0;           // h hat - h (calibrating methods)
  double yaw_bias_error_deg = 0.0;  // delta psi hat - delta psi (calibrating methods)
};

struct RunResult {
  std::uint64_t run_index = 0;
  int goi_bearings = 0;
  int target_bearings = 0;
  std::vector<MethodResult> methods;         // in a fixed order: usual, paper, ...
  estimator::CalibrationResult calibration;  // the paper's, with the eq (16) trace
  TruthKnown truth_known;                    // Observations::truth_known: what was scored
  const MethodResult* Find(const std::string& name) const;
};

// The solver settings of the joint methods. The scenario has no keys for
// them (its estimator block is the paper's); the defaults are what `geoloc`
// runs, and a test or a bench may change them here.
struct JointMethodOptions {
  estimator::JointEstimatorOptions joint;  // the calibration of "joint" and "joint_fused"
  estimator::TargetFusionOptions fusion;   // the target of "joint_fused"
  std::string Check() const;               // empty when valid
};

// Throws scenes::InputError when `joint_options.Check()` fails; an estimator
// that fails is a method's outcome (MethodResult::reason), never a throw.
RunResult EstimateAndScore(const scenes::Scenario& scenario, const Observations& observations,
                           std::uint64_t run_index, const JointMethodOptions& joint_options = {});

// The truth of the relative altitude h = down_v - down_goi (paper sign) that
// a calibration is scored against. On a level flight it is the flight's one
// altitude above the GOI. A climbing flight (waypoints with altitude
// changes, loiter only) has no one h: the estimator's h is measured from its
// reference altitude `reference_down_m` (docs/conventions.md, "Calibration
// reference altitude"), so the truth is the GOI below that reference, and
// h's error is the GOI's down error.
double TrueRelativeAltitudeM(const scenes::Scenario& scenario, double reference_down_m);
// The level flight's h, or nothing for a climbing one.
std::optional<double> LevelFlightTrueRelativeAltitudeM(const scenes::Scenario& scenario);

// CollectObservations over a SyntheticObservationSource, then EstimateAndScore.
RunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                       std::uint64_t run_index, const JointMethodOptions& joint_options = {});

}  // namespace geoloc::harness
