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
#include "geoloc/harness/sources/observation.h"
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

// The bearings of one of scenario.other_targets over a run.
struct OtherTargetBearings {
  std::vector<estimator::Bearing> bearings;  // every frame it is detected
  std::vector<int> frames;                   // their frame indices
  int frames_in_view = 0;                    // truth: frames it projects into the image
  int shot_frame = 0;                        // the frame nearest its shot_time_s
  bool in_view_at_shot = false;              // detected at shot_frame
  estimator::Bearing shot_bearing;           // at shot_frame
  double shot_time_s = 0.0;                  // shot_frame's time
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
  std::vector<int> target_bearing_frames;           // the frame of each target bearing
  std::vector<OtherTargetBearings> other_targets;   // per scenario.other_targets item
  TruthKnown truth_known;                           // what the scoring may use
};

// Observes every frame of `source` and undistorts the sightings into bearings.
// `on_frame`, if set, is called after each frame (progress, saving frames).
Observations CollectObservations(
    const scenes::Scenario& scenario, ObservationSource& source,
    const std::function<void(const FrameObservation&)>& on_frame = nullptr);
// The same for any frame timing: `shot_frame` is the single-shot frame's
// index (the scenario's is the frame nearest target.shot_time_s).
// `other_shot_frames` are the other targets' (one per frame's other_targets
// sighting; missing ones are frame 0).
Observations CollectObservations(
    const scenes::CameraIntrinsics& camera, int shot_frame, ObservationSource& source,
    const std::function<void(const FrameObservation&)>& on_frame = nullptr,
    const std::vector<int>& other_shot_frames = {});

// The frame nearest a shot time (target.shot_time_s snaps to it).
int ShotFrame(const scenes::Scenario& scenario, double shot_time_s);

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

// The joint ML calibration of a run (Sec. III's unknowns by Ceres), shared
// by every target: the "joint" and "joint_fused" methods locate each with it.
struct JointCalibrationState {
  bool ok = false;
  std::string reason, message;  // why not ok
  estimator::GoiCalibration calibration;
  Eigen::Matrix2d calibration_cov = Eigen::Matrix2d::Zero();  // [delta psi, GOI down]
  double calibration_nees = 0.0;                              // [GOI, delta psi], 4 dof
  bool capped = false;  // the solve stopped at its iteration cap
  std::string capped_message;
};

// One single-frame fix of a target by one method (TargetResult::frames).
struct TargetFrameFix {
  std::string method;  // "usual", "terrain", "paper", "joint"
  bool ok = false;
  std::string reason;                                     // snake_case cause when not ok
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();     // the estimate, NED metres
  Eigen::Vector3d error_ned_m = Eigen::Vector3d::Zero();  // estimate - truth at the frame
};

// A target located from one frame, for every frame that detects it: how a
// moving target is scored (its truth is PositionAt the frame's time), and
// the per-frame track a tracking estimator would start from.
struct TargetFrameResult {
  int frame = 0;
  double time_s = 0.0;
  Eigen::Vector3d truth_in_nav = Eigen::Vector3d::Zero();  // the target at time_s, NED metres
  std::vector<TargetFrameFix> fixes;                       // per single-frame method, in order
};

// What a run made of one target (RunResult::targets).
struct TargetResult {
  std::string name;
  scenes::TargetRole role = scenes::TargetRole::kPrimary;
  bool moves = false;
  int frames_in_view = -1;  // truth (-1 when the run knows no camera pose)
  int frames_detected = 0;
  // At its shot frame, every method as RunResult::methods: filled for a
  // secondary target; the primary's are RunResult::methods; a decoy has none.
  std::vector<MethodResult> shot;
  double shot_time_s = 0.0;  // the shot frame's time (not for a decoy)
  Eigen::Vector3d truth_at_shot_in_nav = Eigen::Vector3d::Zero();  // where it is then, NED m
  // Every frame that detects it (not for a decoy), in frame order.
  std::vector<TargetFrameResult> frames;
};

struct RunResult {
  std::uint64_t run_index = 0;
  int goi_bearings = 0;
  int target_bearings = 0;
  std::vector<MethodResult> methods;         // in a fixed order: usual, paper, ...
  estimator::CalibrationResult calibration;  // the paper's, with the eq (16) trace
  TruthKnown truth_known;                    // Observations::truth_known: what was scored
  // The calibrations every target shares: the paper's outcome (name
  // "paper": ok, or why it failed) and the joint one.
  MethodResult paper_calibration;
  JointCalibrationState joint;
  // Every target, the primary first (scenario.AllTargets() order): its
  // single-frame fixes over the frames, and a secondary's shot results.
  // Filled by ScoreTargets (geoloc run and estimate), not by EstimateAndScore.
  std::vector<TargetResult> targets;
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

// Fills result.targets: for every target of the scenario (the primary
// first) each frame that detects it located by every selected single-frame
// method (usual, terrain, paper, joint) and scored against the target's
// position at that frame's time; for each secondary target, every selected
// method at its own shot frame, as result.methods is for the primary. Uses
// the calibrations EstimateAndScore left in `result`.
// `per_frame` false: the secondary targets' shots only (what a Monte Carlo
// study aggregates), no TargetResult::frames.
void ScoreTargets(const scenes::Scenario& scenario, const Observations& observations,
                  RunResult& result, const JointMethodOptions& joint_options = {},
                  bool per_frame = true);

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
