#include "geoloc/harness/synthetic_run.h"

#include <cmath>

#include "geoloc/estimator/rotation.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/harness/estimator_config.h"
#include "geoloc/harness/sensor_simulator.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
namespace {

// Projects a world point at the truth pose; empty when out of view.
std::optional<Eigen::Vector2d> ProjectAtTruth(const scenes::CameraModel& camera,
                                              const Eigen::Matrix3d& R_body_from_camera,
                                              const scenes::TruthPose& pose,
                                              const Eigen::Vector3d& p_in_nav) {
  const Eigen::Matrix3d R_nav_from_camera =
      estimator::RotationNavFromBody(AttitudeOf(pose)) * R_body_from_camera;
  const Eigen::Vector3d p_in_camera = R_nav_from_camera.transpose() * (p_in_nav - pose.p_in_nav);
  auto pixel = camera.Project(p_in_camera);
  if (!pixel || !camera.InImage(*pixel)) return std::nullopt;
  return pixel;
}

}  // namespace

SyntheticObservations ObserveSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                                       std::uint64_t run_index) {
  SyntheticObservations obs;
  const scenes::Trajectory trajectory(scenario.flight);
  const scenes::CameraModel camera(scenario.camera.intrinsics);
  const Eigen::Matrix3d R_body_from_camera = BodyFromCameraFor(scenario);
  const NavTimeline nav = SimulateNavigation(trajectory, scenario.sensors, seed, run_index);
  PixelNoise pixel_noise(scenario.sensors.sigma_px, seed, run_index);

  const double period = 1.0 / scenario.camera.frame_rate_hz;
  obs.frames = static_cast<int>(std::floor(trajectory.duration_s() / period + 1e-9)) + 1;
  const int shot_frame = static_cast<int>(std::lround(scenario.target.shot_time_s / period));
  for (int k = 0; k < obs.frames; ++k) {
    const scenes::TruthPose truth = trajectory.At(k * period);
    const estimator::NavMeasurement measured = nav.At(truth.time_s);
    // Both draws happen every frame, in view or not (determinism contract).
    const Eigen::Vector2d goi_noise = pixel_noise.Draw();
    const Eigen::Vector2d target_noise = pixel_noise.Draw();
    if (auto px = ProjectAtTruth(camera, R_body_from_camera, truth, scenario.goi.p_in_nav)) {
      estimator::Bearing b;
      b.nav = measured;
      b.xy_image = camera.NormalizedFromPixel(*px + goi_noise);
      obs.goi_bearings.push_back(b);
    }
    if (k == shot_frame) obs.target_shot_time_s = truth.time_s;
    if (auto px = ProjectAtTruth(camera, R_body_from_camera, truth, scenario.target.p_in_nav)) {
      estimator::Bearing b;
      b.nav = measured;
      b.xy_image = camera.NormalizedFromPixel(*px + target_noise);
      obs.target_bearings.push_back(b);
      if (k == shot_frame) {
        obs.target_in_view = true;
        obs.target_bearing = b;
      }
    }
  }
  return obs;
}

const MethodResult* SyntheticRunResult::Find(const std::string& name) const {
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
MethodResult UsualApproach(const SyntheticObservations& obs,
                           const Eigen::Matrix3d& R_body_from_camera,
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
  m.target_error_ned_m = fix.p_in_nav - target;
  return m;
}

// The paper's method: calibrate on the GOI (Sec. III), then eqs (17)-(18).
MethodResult PaperMethod(const scenes::Scenario& scenario, const SyntheticObservations& obs,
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
  m.target_error_ned_m = fix.p_in_nav - scenario.target.p_in_nav;
  // The truth of h: the GOI below the (constant) flight altitude, paper sign.
  const double true_h = -scenario.flight.altitude_m - scenario.goi.p_in_nav.z();
  m.h_error_m = calibration->calibration.h_m - true_h;
  m.yaw_bias_error_deg =
      estimator::RadToDeg(calibration->calibration.yaw_bias_rad) - scenario.sensors.yaw_bias_deg;
  return m;
}

}  // namespace

SyntheticRunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                                std::uint64_t run_index) {
  SyntheticRunResult r;
  r.run_index = run_index;
  const SyntheticObservations obs = ObserveSynthetic(scenario, seed, run_index);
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
