#include "geoloc/harness/evaluation.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "geoloc/estimator/consistency.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/target_fusion.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/estimator/terrain_geolocation.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/estimator_config.h"
#include "geoloc/harness/feasibility.h"
#include "geoloc/harness/synthetic_source.h"
#include "geoloc/harness/terrain_model.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
Observations CollectObservations(const scenes::Scenario& scenario, ObservationSource& source,
                                 const std::function<void(const FrameObservation&)>& on_frame) {
  const int shot_frame =
      static_cast<int>(std::lround(scenario.target.shot_time_s * scenario.camera.frame_rate_hz));
  return CollectObservations(scenario.camera.intrinsics, shot_frame, source, on_frame);
}

Observations CollectObservations(const scenes::CameraIntrinsics& intrinsics, int shot_frame,
                                 ObservationSource& source,
                                 const std::function<void(const FrameObservation&)>& on_frame) {
  Observations obs;
  const scenes::CameraModel camera(intrinsics);
  obs.frames.reserve(source.frame_count());
  // Every measured pixel is undistorted in one call after the flight (the
  // per-call set-up of OpenCV's undistortion cost more than the
  // undistortion; issue 13): the bearings are filled in at the end.
  std::vector<Eigen::Vector2d> goi_px, target_px;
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
    if (f.target.detected) obs.target_bearings.push_back(bearing(f.target, target_px));
    if (k == shot_frame) {
      obs.target_shot_time_s = f.time_s;
      obs.target_in_view = f.target.detected;
      if (f.target.detected) shot_bearing = static_cast<int>(obs.target_bearings.size()) - 1;
    }
    if (on_frame) on_frame(f);
    obs.frames.push_back(f);
  }
  const std::vector<Eigen::Vector2d> goi_xy = camera.NormalizedFromPixels(goi_px);
  for (std::size_t i = 0; i < goi_xy.size(); ++i) obs.goi_bearings[i].xy_image = goi_xy[i];
  const std::vector<Eigen::Vector2d> target_xy = camera.NormalizedFromPixels(target_px);
  for (std::size_t i = 0; i < target_xy.size(); ++i) obs.target_bearings[i].xy_image = target_xy[i];
  if (shot_bearing >= 0) obs.target_bearing = obs.target_bearings[shot_bearing];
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
                     const Eigen::Vector3d& target_in_nav, MethodResult& m) {
  m.ok = true;
  m.target_in_nav = target_in_nav;
  m.target_error_ned_m = target_in_nav - scenario.target.p_in_nav;
  m.h_m = cal.h_m;
  m.yaw_bias_deg = geometry::RadToDeg(cal.yaw_bias_rad);
  m.h_error_m = cal.h_m - TrueRelativeAltitudeM(scenario, cal.reference_down_m);
  m.yaw_bias_error_deg = m.yaw_bias_deg - scenario.sensors.yaw_bias_deg;
}

// Scores a non-calibrating method's target fix (or its failure).
void ScoreFix(const scenes::Scenario& scenario, const estimator::TargetFix& fix, MethodResult& m) {
  if (fix.status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(fix.status), fix.message);
    return;
  }
  m.ok = true;
  m.target_in_nav = fix.p_in_nav;
  m.target_error_ned_m = fix.p_in_nav - scenario.target.p_in_nav;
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
    const int shot = static_cast<int>(
        std::lround(scenario_.target.shot_time_s * scenario_.camera.frame_rate_hz));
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

bool NeedShot(const Observations& obs, MethodResult& m, FailureWords& words) {
  if (obs.target_in_view) return true;
  Fail(m, "target_not_in_view", words.MissingShot());
  return false;
}

// The usual approach: raw yaw, true target altitude (Table II).
MethodResult UsualApproach(const scenes::Scenario& scenario, const Observations& obs,
                           const Eigen::Matrix3d& R_body_from_camera, FailureWords& words) {
  MethodResult m;
  m.name = "usual";
  if (!NeedShot(obs, m, words)) return m;
  ScoreFix(scenario,
           estimator::LocateTargetUsualApproach(obs.target_bearing, R_body_from_camera,
                                                scenario.target.p_in_nav.z()),
           m);
  return m;
}

// The terrain-model baseline (OpenAthena-style): the raw-yaw ray cast onto
// the terrain model, with the scenario's terrain height error: the world's
// tilted_plane or heightmap, else the flat ground through the target
// (harness/terrain_model.h).
MethodResult TerrainApproach(const scenes::Scenario& scenario, const Observations& obs,
                             const Eigen::Matrix3d& R_body_from_camera, FailureWords& words) {
  MethodResult m;
  m.name = "terrain";
  if (!NeedShot(obs, m, words)) return m;
  estimator::TerrainRayCastOptions o;
  o.terrain_height_error_m = scenario.estimator.terrain_height_error_m;
  ScoreFix(scenario,
           estimator::LocateTargetOnTerrain(obs.target_bearing, R_body_from_camera,
                                            TerrainModelFor(scenario), o),
           m);
  return m;
}

// The paper's method: calibrate on the GOI (Sec. III), then eqs (17)-(18).
MethodResult PaperMethod(const scenes::Scenario& scenario, const Observations& obs,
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
    return m;
  }
  if (!NeedShot(obs, m, words)) return m;
  const estimator::TargetFix fix = estimator::LocateTargetSingleShot(
      obs.target_bearing, R_body_from_camera, calibration->calibration);
  if (fix.status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(fix.status), fix.message);
    return m;
  }
  ScoreCalibrated(scenario, calibration->calibration, fix.p_in_nav, m);
  return m;
}

// Beyond the paper: the joint ML calibration from the paper's start, the
// single shot with it ("joint"), and the target fused over every frame that
// sees it with a robust loss ("joint_fused").
void JointMethods(const scenes::Scenario& scenario, const Observations& obs,
                  const Eigen::Matrix3d& R_body_from_camera,
                  const estimator::CalibrationResult& paper, const MethodResult& paper_result,
                  const JointMethodOptions& options, FailureWords& words,
                  std::vector<MethodResult>& out) {
  MethodResult single, fused;
  single.name = "joint";
  fused.name = "joint_fused";
  single.calibrates = fused.calibrates = true;
  auto fail_both = [&](const std::string& reason, const std::string& message) {
    Fail(single, reason, message);
    Fail(fused, reason, message);
    out.push_back(single);
    out.push_back(fused);
  };
  if (paper.status != estimator::Status::kOk || obs.goi_bearings.size() < 2) {
    fail_both(paper_result.reason.empty() ? "initialisation_failed" : paper_result.reason,
              "the joint estimator starts from the paper's calibration, which failed: " +
                  paper_result.message);
    return;
  }
  const estimator::MeasurementNoise noise = NoiseModelFor(scenario);
  const estimator::JointEstimate joint = estimator::EstimateJoint(
      obs.goi_bearings, R_body_from_camera, noise, paper.calibration, options.joint);
  // A solve capped at its iterations (kIterationLimit) still gives the
  // estimate: it is scored, and marked `capped` for Monte Carlo to count.
  if (!estimator::HasEstimate(joint.status)) {
    fail_both(estimator::StatusName(joint.status), joint.message);
    return;
  }
  const bool joint_capped = joint.status == estimator::Status::kIterationLimit;
  auto mark_capped = [](MethodResult& m, const std::string& message) {
    m.capped = true;
    m.message += (m.message.empty() ? "" : "; ") + message;
  };
  // NEES of [GOI north, east, down, delta psi] against the solver's covariance.
  Eigen::Vector4d error;
  error << joint.goi_in_nav - scenario.goi.p_in_nav,
      joint.calibration.yaw_bias_rad - geometry::DegToRad(scenario.sensors.yaw_bias_deg);
  const double calibration_nees = estimator::Nees(error, joint.covariance.topLeftCorner<4, 4>());

  if (NeedShot(obs, single, words)) {
    const estimator::TargetFix fix = estimator::LocateTargetSingleShot(
        obs.target_bearing, R_body_from_camera, joint.calibration);
    if (fix.status == estimator::Status::kOk) {
      ScoreCalibrated(scenario, joint.calibration, fix.p_in_nav, single);
      single.nees = calibration_nees;
      single.nees_dof = 4;
      if (joint_capped) mark_capped(single, joint.message);
    } else {
      Fail(single, estimator::StatusName(fix.status), fix.message);
    }
  }

  if (obs.target_bearings.empty()) {
    Fail(fused, "target_never_in_view",
         "the target is detected in no frame" +
             (obs.truth_known.camera_pose ? ": " + words.MissingShot() : std::string()));
  } else {
    Eigen::Matrix2d cal_cov;  // [delta psi, GOI down]
    cal_cov << joint.covariance(3, 3), joint.covariance(3, 2), joint.covariance(2, 3),
        joint.covariance(2, 2);
    const estimator::FusedTarget t = estimator::FuseTarget(
        obs.target_bearings, R_body_from_camera, noise, joint.calibration, cal_cov, options.fusion);
    if (estimator::HasEstimate(t.status)) {
      ScoreCalibrated(scenario, joint.calibration, t.p_in_nav, fused);
      fused.nees = estimator::Nees(fused.target_error_ned_m, t.covariance);
      fused.nees_dof = 3;
      fused.has_covariance = true;
      fused.target_covariance_ned_m2 = t.covariance;
      if (joint_capped) mark_capped(fused, joint.message);
      if (t.status == estimator::Status::kIterationLimit) mark_capped(fused, t.message);
    } else {
      Fail(fused, estimator::StatusName(t.status), t.message);
    }
  }
  out.push_back(single);
  out.push_back(fused);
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
  for (const auto* list : {&obs.goi_bearings, &obs.target_bearings}) {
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
  std::vector<MethodResult> all;
  FailureWords words(scenario, obs);
  if (scenario.estimator.Runs("usual")) {
    all.push_back(UsualApproach(scenario, obs, R_body_from_camera, words));
  }
  if (scenario.estimator.Runs("terrain")) {
    all.push_back(TerrainApproach(scenario, obs, R_body_from_camera, words));
  }
  const bool joint = scenario.estimator.Runs("joint") || scenario.estimator.Runs("joint_fused");
  if (scenario.estimator.Runs("paper") || joint) {
    all.push_back(PaperMethod(scenario, obs, R_body_from_camera, &r.calibration, words));
    if (joint) {
      JointMethods(scenario, obs, R_body_from_camera, r.calibration, all.back(), joint_options,
                   words, all);
    }
  }
  for (MethodResult& m : all) {
    if (scenario.estimator.Runs(m.name)) r.methods.push_back(std::move(m));
  }
  return r;
}

}  // namespace geoloc::harness
