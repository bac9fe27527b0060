#include "geoloc/harness/evaluation/evaluation.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "geoloc/estimator/consistency.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/target_fusion.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/estimator/terrain_geolocation.h"
#include "geoloc/geometry/frame_timing.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
int ShotFrame(const scenes::Scenario& scenario, double shot_time_s) {
  return geometry::NearestSample(shot_time_s, scenario.camera.frame_rate_hz,
                                 scenes::FrameCount(scenario));
}

Observations CollectObservations(const scenes::Scenario& scenario, ObservationSource& source,
                                 const std::function<void(const FrameObservation&)>& on_frame) {
  std::vector<int> other_shot_frames;
  for (const scenes::TargetSpec& t : scenario.other_targets) {
    other_shot_frames.push_back(ShotFrame(scenario, t.shot_time_s));
  }
  return CollectObservations(scenario.camera.intrinsics,
                             ShotFrame(scenario, scenario.target.shot_time_s), source, on_frame,
                             other_shot_frames);
}

Observations CollectObservations(const scenes::CameraIntrinsics& intrinsics, int shot_frame,
                                 ObservationSource& source,
                                 const std::function<void(const FrameObservation&)>& on_frame,
                                 const std::vector<int>& other_shot_frames) {
  Observations obs;
  const scenes::CameraModel camera(intrinsics);
  obs.frames.reserve(source.frame_count());
  // Every measured pixel is undistorted in one call after the flight (the
  // per-call set-up of OpenCV's undistortion cost more than the
  // undistortion; issue 13): the bearings are filled in at the end.
  std::vector<Eigen::Vector2d> goi_px, target_px;
  std::vector<std::vector<Eigen::Vector2d>> other_px;
  std::vector<int> other_shot_bearing;
  int shot_bearing = -1;  // index into target_bearings of the shot frame's
  for (int k = 0; k < source.frame_count(); ++k) {
    const FrameObservation f = source.Observe(k);
    auto bearing = [&](const PointSighting& s, std::vector<Eigen::Vector2d>& pixels) {
      estimator::Bearing b;
      b.nav = f.nav;
      if (f.gimbal_reported) b.R_body_from_camera = scenes::BodyFromGimbal(*f.gimbal_reported);
      pixels.push_back(s.measured_px);
      return b;
    };
    if (f.goi.detected) obs.goi_bearings.push_back(bearing(f.goi, goi_px));
    if (f.target.detected) {
      obs.target_bearings.push_back(bearing(f.target, target_px));
      obs.target_bearing_frames.push_back(k);
    }
    if (k == shot_frame) {
      obs.target_shot_time_s = f.time_s;
      obs.target_in_view = f.target.detected;
      if (f.target.detected) shot_bearing = static_cast<int>(obs.target_bearings.size()) - 1;
    }
    if (obs.other_targets.size() < f.other_targets.size()) {
      obs.other_targets.resize(f.other_targets.size());
      other_px.resize(f.other_targets.size());
      other_shot_bearing.resize(f.other_targets.size(), -1);
      for (std::size_t j = 0; j < obs.other_targets.size(); ++j) {
        obs.other_targets[j].shot_frame = j < other_shot_frames.size() ? other_shot_frames[j] : 0;
      }
    }
    for (std::size_t j = 0; j < f.other_targets.size(); ++j) {
      OtherTargetBearings& o = obs.other_targets[j];
      const PointSighting& sighting = f.other_targets[j];
      o.frames_in_view += sighting.in_view ? 1 : 0;
      if (sighting.detected) {
        o.bearings.push_back(bearing(sighting, other_px[j]));
        o.frames.push_back(k);
      }
      if (k == o.shot_frame) {
        o.shot_time_s = f.time_s;
        o.in_view_at_shot = sighting.detected;
        if (sighting.detected) other_shot_bearing[j] = static_cast<int>(o.bearings.size()) - 1;
      }
    }
    if (on_frame) on_frame(f);
    obs.frames.push_back(f);
  }
  const std::vector<Eigen::Vector2d> goi_xy = camera.NormalizedFromPixels(goi_px);
  for (std::size_t i = 0; i < goi_xy.size(); ++i) obs.goi_bearings[i].xy_image = goi_xy[i];
  const std::vector<Eigen::Vector2d> target_xy = camera.NormalizedFromPixels(target_px);
  for (std::size_t i = 0; i < target_xy.size(); ++i) obs.target_bearings[i].xy_image = target_xy[i];
  if (shot_bearing >= 0) obs.target_bearing = obs.target_bearings[shot_bearing];
  for (std::size_t j = 0; j < obs.other_targets.size(); ++j) {
    OtherTargetBearings& o = obs.other_targets[j];
    if (other_px[j].empty()) continue;
    const std::vector<Eigen::Vector2d> xy = camera.NormalizedFromPixels(other_px[j]);
    for (std::size_t i = 0; i < xy.size(); ++i) o.bearings[i].xy_image = xy[i];
    if (other_shot_bearing[j] >= 0) o.shot_bearing = o.bearings[other_shot_bearing[j]];
  }
  obs.frames_flown = source.frame_count();
  return obs;
}

const MethodResult* RunResult::Find(const std::string& name) const {
  for (const MethodResult& m : methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::optional<double> LevelFlightTrueRelativeAltitudeM(const scenes::Scenario& scenario) {
  const scenes::Trajectory trajectory(scenario.flight);
  if (trajectory.path().Climbs()) return std::nullopt;
  // The GOI below the (constant) flight altitude, paper sign.
  return trajectory.At(0.0).p_in_nav.z() - scenario.goi.p_in_nav.z();
}

double TrueRelativeAltitudeM(const scenes::Scenario& scenario, double reference_down_m) {
  return LevelFlightTrueRelativeAltitudeM(scenario).value_or(reference_down_m -
                                                             scenario.goi.p_in_nav.z());
}

namespace {

void Fail(MethodResult& m, const std::string& reason, const std::string& message) {
  m.ok = false;
  m.reason = reason;
  m.message = message;
}

// Scores a calibration and a target fix into a calibrating method's result.
void ScoreCalibrated(const scenes::Scenario& scenario, const estimator::GoiCalibration& cal,
                     const Eigen::Vector3d& target_in_nav, const Eigen::Vector3d& truth_in_nav,
                     MethodResult& m) {
  m.ok = true;
  m.target_in_nav = target_in_nav;
  m.target_error_ned_m = target_in_nav - truth_in_nav;
  m.h_m = cal.h_m;
  m.yaw_bias_deg = geometry::RadToDeg(cal.yaw_bias_rad);
  m.h_error_m = cal.h_m - TrueRelativeAltitudeM(scenario, cal.reference_down_m);
  m.yaw_bias_error_deg = m.yaw_bias_deg - scenario.sensors.yaw_bias_deg;
}

// Scores a non-calibrating method's target fix (or its failure).
void ScoreFix(const estimator::TargetFix& fix, const Eigen::Vector3d& truth_in_nav,
              MethodResult& m) {
  if (fix.status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(fix.status), fix.message);
    return;
  }
  m.ok = true;
  m.target_in_nav = fix.p_in_nav;
  m.target_error_ned_m = fix.p_in_nav - truth_in_nav;
}

std::string Num(double value) { return scenes::MessageNumber(value, 10); }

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

TargetView PrimaryView(const scenes::Scenario& scenario, const Observations& obs,
                       FailureWords& words) {
  TargetView v;
  v.spec = &scenario.target;
  v.in_view_at_shot = obs.target_in_view;
  v.shot = &obs.target_bearing;
  v.bearings = &obs.target_bearings;
  v.truth_at_shot = scenario.target.PositionAt(obs.target_shot_time_s);
  v.missing_shot = [&words] { return words.MissingShot(); };
  return v;
}

TargetView OtherView(const scenes::Scenario& scenario, const Observations& obs, std::size_t j) {
  TargetView v;
  const scenes::TargetSpec& t = scenario.other_targets[j];
  const OtherTargetBearings& o = obs.other_targets[j];
  v.spec = &t;
  v.in_view_at_shot = o.in_view_at_shot;
  v.shot = &o.shot_bearing;
  v.bearings = &o.bearings;
  v.truth_at_shot = t.PositionAt(o.shot_time_s);
  const std::string key = scenario.TargetKey(j + 1);
  v.missing_shot = [key, &t, &o] {
    std::string m = key + " (\"" + t.name + "\") is not detected at its shot frame " +
                    std::to_string(o.shot_frame) + " (t = " + Num(o.shot_time_s) + " s; " + key +
                    ".shot_time_s snaps to the nearest frame); it is detected in " +
                    std::to_string(o.frames.size()) + " frames";
    if (!o.frames.empty()) m += ", first at frame " + std::to_string(o.frames.front());
    return m + "; move " + key + ".shot_time_s to a frame that sees it";
  };
  return v;
}

bool NeedShot(const TargetView& t, MethodResult& m) {
  if (t.in_view_at_shot) return true;
  Fail(m, "target_not_in_view", t.missing_shot());
  return false;
}

// The usual approach: raw yaw, true target altitude (Table II).
MethodResult UsualApproach(const TargetView& t, const Eigen::Matrix3d& R_body_from_camera) {
  MethodResult m;
  m.name = "usual";
  if (!NeedShot(t, m)) return m;
  ScoreFix(estimator::LocateTargetUsualApproach(*t.shot, R_body_from_camera, t.truth_at_shot.z()),
           t.truth_at_shot, m);
  return m;
}

// The terrain-model baseline (OpenAthena-style): the raw-yaw ray cast onto
// the terrain model, with the scenario's terrain height error: the world's
// tilted_plane or heightmap, else the flat ground through the target
// (harness/terrain_model.h).
MethodResult TerrainApproach(const scenes::Scenario& scenario, const TargetView& t,
                             const Eigen::Matrix3d& R_body_from_camera) {
  MethodResult m;
  m.name = "terrain";
  if (!NeedShot(t, m)) return m;
  estimator::TerrainRayCastOptions o;
  o.terrain_height_error_m = scenario.estimator.terrain_height_error_m;
  ScoreFix(estimator::LocateTargetOnTerrain(*t.shot, R_body_from_camera,
                                            TerrainModelFor(scenario, t.truth_at_shot.z()), o),
           t.truth_at_shot, m);
  return m;
}

// The paper's calibration on the GOI (Sec. III), or why there is none.
MethodResult PaperCalibration(const scenes::Scenario& scenario, const Observations& obs,
                              const Eigen::Matrix3d& R_body_from_camera,
                              estimator::CalibrationResult* calibration, FailureWords& words) {
  MethodResult m;
  m.name = "paper";
  m.calibrates = true;
  if (obs.goi_bearings.size() < 2) {
    Fail(m, obs.goi_bearings.empty() ? "goi_never_in_view" : "too_few_bearings",
         words.GoiShortfall());
    return m;
  }
  const estimator::MeasurementNoise noise = NoiseModelFor(scenario);
  *calibration = scenario.maneuver == scenes::Maneuver::kOverflight
                     ? estimator::CalibrateOverflight(obs.goi_bearings, R_body_from_camera, noise,
                                                      OverflightOptionsFor(scenario))
                     : estimator::CalibrateLoiter(obs.goi_bearings, R_body_from_camera, noise,
                                                  LoiterOptionsFor(scenario));
  if (calibration->status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(calibration->status), calibration->message);
  } else {
    m.ok = true;  // calibrated; the target is located per target (PaperTarget)
  }
  return m;
}

// The paper's method for one target: eqs (17)-(18) with the calibration.
MethodResult PaperTarget(const scenes::Scenario& scenario, const TargetView& t,
                         const Eigen::Matrix3d& R_body_from_camera,
                         const estimator::CalibrationResult& calibration,
                         const MethodResult& calibrated) {
  MethodResult m = calibrated;
  if (!calibrated.ok) return m;
  m.ok = false;
  if (!NeedShot(t, m)) return m;
  const estimator::TargetFix fix =
      estimator::LocateTargetSingleShot(*t.shot, R_body_from_camera, calibration.calibration);
  if (fix.status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(fix.status), fix.message);
    return m;
  }
  ScoreCalibrated(scenario, calibration.calibration, fix.p_in_nav, t.truth_at_shot, m);
  return m;
}

void MarkCapped(MethodResult& m, const std::string& message) {
  m.capped = true;
  m.message += (m.message.empty() ? "" : "; ") + message;
}

// Beyond the paper: the joint ML calibration from the paper's start, shared
// by every target (JointCalibrationState), then per target the single shot
// with it ("joint") and the target fused over every frame that sees it
// with a robust loss ("joint_fused").
JointCalibrationState JointCalibrate(const scenes::Scenario& scenario, const Observations& obs,
                                     const Eigen::Matrix3d& R_body_from_camera,
                                     const estimator::CalibrationResult& paper,
                                     const MethodResult& paper_result,
                                     const JointMethodOptions& options) {
  JointCalibrationState j;
  if (paper.status != estimator::Status::kOk || obs.goi_bearings.size() < 2) {
    j.reason = paper_result.reason.empty() ? "initialisation_failed" : paper_result.reason;
    j.message = "the joint estimator starts from the paper's calibration, which failed: " +
                paper_result.message;
    return j;
  }
  const estimator::MeasurementNoise noise = NoiseModelFor(scenario);
  const estimator::JointEstimate joint = estimator::EstimateJoint(
      obs.goi_bearings, R_body_from_camera, noise, paper.calibration, options.joint);
  // A solve capped at its iterations (kIterationLimit) still gives the
  // estimate: it is scored, and marked `capped` for Monte Carlo to count.
  if (!estimator::HasEstimate(joint.status)) {
    j.reason = estimator::StatusName(joint.status);
    j.message = joint.message;
    return j;
  }
  j.ok = true;
  j.calibration = joint.calibration;
  j.capped = joint.status == estimator::Status::kIterationLimit;
  if (j.capped) j.capped_message = joint.message;
  // NEES of [GOI north, east, down, delta psi] against the solver's covariance.
  Eigen::Vector4d error;
  error << joint.goi_in_nav - scenario.goi.p_in_nav,
      joint.calibration.yaw_bias_rad - geometry::DegToRad(scenario.sensors.yaw_bias_deg);
  j.calibration_nees = estimator::Nees(error, joint.covariance.topLeftCorner<4, 4>());
  // [delta psi, GOI down], what the target fusion propagates.
  j.calibration_cov << joint.covariance(3, 3), joint.covariance(3, 2), joint.covariance(2, 3),
      joint.covariance(2, 2);
  return j;
}

void JointTargets(const scenes::Scenario& scenario, const TargetView& t,
                  const Eigen::Matrix3d& R_body_from_camera, const JointCalibrationState& joint,
                  const JointMethodOptions& options, bool truth_camera_pose,
                  std::vector<MethodResult>& out) {
  MethodResult single, fused;
  single.name = "joint";
  fused.name = "joint_fused";
  single.calibrates = fused.calibrates = true;
  if (!joint.ok) {
    Fail(single, joint.reason, joint.message);
    Fail(fused, joint.reason, joint.message);
    out.push_back(single);
    out.push_back(fused);
    return;
  }
  if (NeedShot(t, single)) {
    const estimator::TargetFix fix =
        estimator::LocateTargetSingleShot(*t.shot, R_body_from_camera, joint.calibration);
    if (fix.status == estimator::Status::kOk) {
      ScoreCalibrated(scenario, joint.calibration, fix.p_in_nav, t.truth_at_shot, single);
      single.nees = joint.calibration_nees;
      single.nees_dof = 4;
      if (joint.capped) MarkCapped(single, joint.capped_message);
    } else {
      Fail(single, estimator::StatusName(fix.status), fix.message);
    }
  }

  if (t.spec->moves()) {
    // Fusing every frame's bearing assumes one position (eq (17) per frame,
    // then a weighted mean): a moving target has none.
    Fail(fused, "moving_target",
         "joint_fused fuses every frame into one position, which a moving target does not "
         "have; its per-frame fixes are in targets.csv");
  } else if (t.bearings->empty()) {
    Fail(fused, "target_never_in_view",
         "the target is detected in no frame" +
             (truth_camera_pose ? ": " + t.missing_shot() : std::string()));
  } else {
    const estimator::FusedTarget f =
        estimator::FuseTarget(*t.bearings, R_body_from_camera, NoiseModelFor(scenario),
                              joint.calibration, joint.calibration_cov, options.fusion);
    if (estimator::HasEstimate(f.status)) {
      ScoreCalibrated(scenario, joint.calibration, f.p_in_nav, t.truth_at_shot, fused);
      fused.nees = estimator::Nees(fused.target_error_ned_m, f.covariance);
      fused.nees_dof = 3;
      fused.has_covariance = true;
      fused.target_covariance_ned_m2 = f.covariance;
      if (joint.capped) MarkCapped(fused, joint.capped_message);
      if (f.status == estimator::Status::kIterationLimit) MarkCapped(fused, f.message);
    } else {
      Fail(fused, estimator::StatusName(f.status), f.message);
    }
  }
  out.push_back(single);
  out.push_back(fused);
}

// Every selected method for one target, in EstimatorSpec::AllMethods' order.
std::vector<MethodResult> MethodsForTarget(const scenes::Scenario& scenario, const TargetView& t,
                                           const Eigen::Matrix3d& R_body_from_camera,
                                           const estimator::CalibrationResult& paper,
                                           const MethodResult& paper_calibrated,
                                           const JointCalibrationState& joint,
                                           const JointMethodOptions& options,
                                           bool truth_camera_pose) {
  std::vector<MethodResult> all;
  if (scenario.estimator.Runs("usual")) all.push_back(UsualApproach(t, R_body_from_camera));
  if (scenario.estimator.Runs("terrain")) {
    all.push_back(TerrainApproach(scenario, t, R_body_from_camera));
  }
  const bool runs_joint =
      scenario.estimator.Runs("joint") || scenario.estimator.Runs("joint_fused");
  if (scenario.estimator.Runs("paper") || runs_joint) {
    all.push_back(PaperTarget(scenario, t, R_body_from_camera, paper, paper_calibrated));
    if (runs_joint) {
      JointTargets(scenario, t, R_body_from_camera, joint, options, truth_camera_pose, all);
    }
  }
  std::vector<MethodResult> selected;
  for (MethodResult& m : all) {
    if (scenario.estimator.Runs(m.name)) selected.push_back(std::move(m));
  }
  return selected;
}

}  // namespace

std::string JointMethodOptions::Check() const {
  if (std::string bad = joint.Check(); !bad.empty()) return bad;
  return fusion.Check();
}

namespace {

// The fixed mount every estimator takes; for a gimbal, whose bearings each
// carry the mount of their reported angles, a placeholder no bearing uses
// (checked: a bearing without its mount would otherwise take it).
Eigen::Matrix3d FixedMountOrChecked(const scenes::Scenario& scenario, const Observations& obs) {
  if (scenario.camera.mount != scenes::CameraMountKind::kGimbal) {
    return scenes::BodyFromCamera(scenario.camera);
  }
  std::vector<const std::vector<estimator::Bearing>*> lists = {&obs.goi_bearings,
                                                               &obs.target_bearings};
  for (const OtherTargetBearings& o : obs.other_targets) lists.push_back(&o.bearings);
  for (const auto* list : lists) {
    for (const estimator::Bearing& b : *list) {
      if (!b.R_body_from_camera) {
        throw scenes::InputError(
            "camera.mount is gimbal but a bearing at t = " + Num(b.nav.time_s) +
            " s has no reported gimbal angles; the source must report them every frame");
      }
    }
  }
  return Eigen::Matrix3d::Identity();
}

}  // namespace

RunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                       std::uint64_t run_index, const JointMethodOptions& joint_options) {
  // Checked before the flight is simulated, not after.
  if (const std::string bad = joint_options.Check(); !bad.empty()) throw scenes::InputError(bad);
  SyntheticObservationSource source(scenario, seed, run_index);
  return EstimateAndScore(scenario, CollectObservations(scenario, source), run_index,
                          joint_options);
}

RunResult EstimateAndScore(const scenes::Scenario& scenario, const Observations& obs,
                           std::uint64_t run_index, const JointMethodOptions& joint_options) {
  // A bad setting would fail every run's joint methods alike: say so once.
  if (const std::string bad = joint_options.Check(); !bad.empty()) throw scenes::InputError(bad);
  RunResult r;
  r.run_index = run_index;
  r.truth_known = obs.truth_known;
  r.goi_bearings = static_cast<int>(obs.goi_bearings.size());
  r.target_bearings = static_cast<int>(obs.target_bearings.size());
  const Eigen::Matrix3d R_body_from_camera = FixedMountOrChecked(scenario, obs);

  // The paper's calibration also starts the joint estimator, so it runs
  // whenever either is asked for; only the selected methods are reported,
  // in the fixed order of EstimatorSpec::AllMethods().
  FailureWords words(scenario, obs);
  const bool joint = scenario.estimator.Runs("joint") || scenario.estimator.Runs("joint_fused");
  if (scenario.estimator.Runs("paper") || joint) {
    r.paper_calibration =
        PaperCalibration(scenario, obs, R_body_from_camera, &r.calibration, words);
    if (joint) {
      r.joint = JointCalibrate(scenario, obs, R_body_from_camera, r.calibration,
                               r.paper_calibration, joint_options);
    }
  }
  r.methods = MethodsForTarget(scenario, PrimaryView(scenario, obs, words), R_body_from_camera,
                               r.calibration, r.paper_calibration, r.joint, joint_options,
                               obs.truth_known.camera_pose);
  return r;
}

namespace {

// Every frame's fix of one target by the single-frame methods.
std::vector<TargetFrameResult> FrameFixes(const scenes::Scenario& scenario,
                                          const scenes::TargetSpec& target,
                                          const std::vector<estimator::Bearing>& bearings,
                                          const std::vector<int>& frames,
                                          const Eigen::Matrix3d& R_body_from_camera,
                                          const RunResult& r) {
  std::vector<TargetFrameResult> out;
  const bool paper_ok = r.paper_calibration.ok && r.calibration.status == estimator::Status::kOk;
  // The scenario's terrain once, not per frame (each frame's flat fallback
  // is the target's own down there).
  const std::shared_ptr<const scenes::Terrain> terrain =
      scenario.estimator.Runs("terrain") ? ScenarioTerrain(scenario) : nullptr;
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    const estimator::Bearing& b = bearings[i];
    TargetFrameResult f;
    f.frame = frames[i];
    f.time_s = b.nav.time_s;
    f.truth_in_nav = target.PositionAt(b.nav.time_s);
    auto add = [&](const std::string& method, const estimator::TargetFix& fix) {
      TargetFrameFix x;
      x.method = method;
      x.ok = fix.status == estimator::Status::kOk;
      if (x.ok) {
        x.p_in_nav = fix.p_in_nav;
        x.error_ned_m = fix.p_in_nav - f.truth_in_nav;
      } else {
        x.reason = estimator::StatusName(fix.status);
      }
      f.fixes.push_back(x);
    };
    auto failed = [&](const std::string& method, const std::string& reason) {
      TargetFrameFix x;
      x.method = method;
      x.reason = reason;
      f.fixes.push_back(x);
    };
    if (scenario.estimator.Runs("usual")) {
      add("usual", estimator::LocateTargetUsualApproach(b, R_body_from_camera, f.truth_in_nav.z()));
    }
    if (scenario.estimator.Runs("terrain")) {
      estimator::TerrainRayCastOptions o;
      o.terrain_height_error_m = scenario.estimator.terrain_height_error_m;
      add("terrain", estimator::LocateTargetOnTerrain(
                         b, R_body_from_camera, TerrainModelFor(terrain, f.truth_in_nav.z()), o));
    }
    if (scenario.estimator.Runs("paper")) {
      if (paper_ok) {
        add("paper",
            estimator::LocateTargetSingleShot(b, R_body_from_camera, r.calibration.calibration));
      } else {
        failed("paper", r.paper_calibration.reason);
      }
    }
    if (scenario.estimator.Runs("joint")) {
      if (r.joint.ok) {
        add("joint", estimator::LocateTargetSingleShot(b, R_body_from_camera, r.joint.calibration));
      } else {
        failed("joint", r.joint.reason);
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

void ScoreTargets(const scenes::Scenario& scenario, const Observations& obs, RunResult& r,
                  const JointMethodOptions& joint_options, bool per_frame) {
  const Eigen::Matrix3d R_body_from_camera = FixedMountOrChecked(scenario, obs);
  r.targets.clear();
  {
    TargetResult t;
    t.name = scenario.target.name;
    t.role = scenario.target.role;
    t.moves = scenario.target.moves();
    if (obs.truth_known.camera_pose) {
      t.frames_in_view = 0;
      for (const FrameObservation& f : obs.frames) t.frames_in_view += f.target.in_view ? 1 : 0;
    }
    t.frames_detected = static_cast<int>(obs.target_bearings.size());
    t.shot_time_s = obs.target_shot_time_s;
    t.truth_at_shot_in_nav = scenario.target.PositionAt(t.shot_time_s);
    if (per_frame) {
      t.frames = FrameFixes(scenario, scenario.target, obs.target_bearings,
                            obs.target_bearing_frames, R_body_from_camera, r);
    }
    r.targets.push_back(std::move(t));
  }
  for (std::size_t j = 0; j < scenario.other_targets.size() && j < obs.other_targets.size(); ++j) {
    const scenes::TargetSpec& spec = scenario.other_targets[j];
    const OtherTargetBearings& o = obs.other_targets[j];
    TargetResult t;
    t.name = spec.name;
    t.role = spec.role;
    t.moves = spec.moves();
    t.frames_in_view = obs.truth_known.camera_pose ? o.frames_in_view : -1;
    t.frames_detected = static_cast<int>(o.bearings.size());
    if (spec.role != scenes::TargetRole::kDecoy) {
      t.shot_time_s = o.shot_time_s;
      t.truth_at_shot_in_nav = spec.PositionAt(t.shot_time_s);
      t.shot = MethodsForTarget(scenario, OtherView(scenario, obs, j), R_body_from_camera,
                                r.calibration, r.paper_calibration, r.joint, joint_options,
                                obs.truth_known.camera_pose);
      if (per_frame)
        t.frames = FrameFixes(scenario, spec, o.bearings, o.frames, R_body_from_camera, r);
    }
    r.targets.push_back(std::move(t));
  }
}

}  // namespace geoloc::harness
