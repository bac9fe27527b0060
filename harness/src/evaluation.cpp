#include "geoloc/harness/evaluation.h"

#include <cmath>

#include "geoloc/estimator/rotation.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/harness/estimator_config.h"
#include "geoloc/harness/synthetic_source.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
Observations CollectObservations(const scenes::Scenario& scenario, ObservationSource& source) {
  Observations obs;
  const scenes::CameraModel camera(scenario.camera.intrinsics);
  obs.frames.reserve(source.frame_count());
  const int shot_frame =
      static_cast<int>(std::lround(scenario.target.shot_time_s * scenario.camera.frame_rate_hz));
  for (int k = 0; k < source.frame_count(); ++k) {
    const FrameObservation f = source.Observe(k);
    auto bearing = [&](const PointSighting& s) {
      estimator::Bearing b;
      b.nav = f.nav;
      b.xy_image = camera.NormalizedFromPixel(s.measured_px);
      return b;
    };
    if (f.goi.detected) obs.goi_bearings.push_back(bearing(f.goi));
    if (f.target.detected) obs.target_bearings.push_back(bearing(f.target));
    if (k == shot_frame) {
      obs.target_shot_time_s = f.time_s;
      obs.target_in_view = f.target.detected;
      if (f.target.detected) obs.target_bearing = obs.target_bearings.back();
    }
    obs.frames.push_back(f);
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

namespace {

void Fail(MethodResult& m, const std::string& reason, const std::string& message) {
  m.ok = false;
  m.reason = reason;
  m.message = message;
}

// The usual approach: raw yaw, true target altitude (Table II).
MethodResult UsualApproach(const Observations& obs, const Eigen::Matrix3d& R_body_from_camera,
                           const Eigen::Vector3d& target) {
  MethodResult m;
  m.name = "usual";
  const estimator::TargetFix fix =
      estimator::LocateTargetUsualApproach(obs.target_bearing, R_body_from_camera, target.z());
  if (fix.status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(fix.status), fix.message);
    return m;
  }
  m.ok = true;
  m.target_in_nav = fix.p_in_nav;
  m.target_error_ned_m = fix.p_in_nav - target;
  return m;
}

// The paper's method: calibrate on the GOI (Sec. III), then eqs (17)-(18).
MethodResult PaperMethod(const scenes::Scenario& scenario, const Observations& obs,
                         const Eigen::Matrix3d& R_body_from_camera,
                         estimator::CalibrationResult* calibration) {
  MethodResult m;
  m.name = "paper";
  m.calibrates = true;
  if (obs.goi_bearings.size() < 2) {
    Fail(m, obs.goi_bearings.empty() ? "goi_never_in_view" : "too_few_bearings",
         "the GOI is in view in " + std::to_string(obs.goi_bearings.size()) +
             " frames; the calibration needs at least 2");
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
  const estimator::TargetFix fix = estimator::LocateTargetSingleShot(
      obs.target_bearing, R_body_from_camera, calibration->calibration);
  if (fix.status != estimator::Status::kOk) {
    Fail(m, estimator::StatusName(fix.status), fix.message);
    return m;
  }
  m.ok = true;
  m.target_in_nav = fix.p_in_nav;
  m.target_error_ned_m = fix.p_in_nav - scenario.target.p_in_nav;
  m.h_m = calibration->calibration.h_m;
  m.yaw_bias_deg = estimator::RadToDeg(calibration->calibration.yaw_bias_rad);
  // The truth of h: the GOI below the (constant) flight altitude, paper sign.
  const double true_h = -scenario.flight.altitude_m - scenario.goi.p_in_nav.z();
  m.h_error_m = calibration->calibration.h_m - true_h;
  m.yaw_bias_error_deg =
      estimator::RadToDeg(calibration->calibration.yaw_bias_rad) - scenario.sensors.yaw_bias_deg;
  return m;
}

}  // namespace

RunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                       std::uint64_t run_index) {
  SyntheticObservationSource source(scenario, seed, run_index);
  return EstimateAndScore(scenario, CollectObservations(scenario, source), run_index);
}

RunResult EstimateAndScore(const scenes::Scenario& scenario, const Observations& obs,
                           std::uint64_t run_index) {
  RunResult r;
  r.run_index = run_index;
  r.goi_bearings = static_cast<int>(obs.goi_bearings.size());
  r.target_bearings = static_cast<int>(obs.target_bearings.size());
  const Eigen::Matrix3d R_body_from_camera = BodyFromCameraFor(scenario);

  if (!obs.target_in_view) {
    for (const char* name : {"usual", "paper"}) {
      MethodResult m;
      m.name = name;
      m.calibrates = m.name != "usual";
      Fail(m, "target_not_in_view",
           "the target is not in view at the shot frame (t = " +
               std::to_string(obs.target_shot_time_s) + " s); move target.shot_time_s");
      r.methods.push_back(m);
    }
    return r;
  }
  r.methods.push_back(UsualApproach(obs, R_body_from_camera, scenario.target.p_in_nav));
  r.methods.push_back(PaperMethod(scenario, obs, R_body_from_camera, &r.calibration));
  return r;
}

}  // namespace geoloc::harness
