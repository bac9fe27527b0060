#include "evaluation_methods.h"

#include <cmath>
#include <string>

#include "geoloc/estimator/consistency.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/target_fusion.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/estimator/terrain_geolocation.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/sources/estimator_config.h"

namespace geoloc::harness::evaluation_internal {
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

}  // namespace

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

}  // namespace geoloc::harness::evaluation_internal
