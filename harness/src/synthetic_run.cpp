#include "geoloc/harness/synthetic_run.h"

#include <cmath>

#include "geoloc/estimator/rotation.h"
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
    if (k == shot_frame) {
      obs.target_shot_time_s = truth.time_s;
      if (auto px = ProjectAtTruth(camera, R_body_from_camera, truth, scenario.target.p_in_nav)) {
        obs.target_in_view = true;
        obs.target_bearing.nav = measured;
        obs.target_bearing.xy_image = camera.NormalizedFromPixel(*px + target_noise);
      }
    }
  }
  return obs;
}

SyntheticRunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                                std::uint64_t run_index) {
  SyntheticRunResult r;
  r.run_index = run_index;
  const SyntheticObservations obs = ObserveSynthetic(scenario, seed, run_index);
  r.goi_bearings = static_cast<int>(obs.goi_bearings.size());
  const Eigen::Matrix3d R_body_from_camera = BodyFromCameraFor(scenario);
  const Eigen::Vector3d& target = scenario.target.p_in_nav;

  if (!obs.target_in_view) {
    for (MethodOutcome* m : {&r.usual, &r.paper}) {
      m->reason = "target_not_in_view";
      m->message = "the target is not in view at the shot frame (t = " +
                   std::to_string(obs.target_shot_time_s) + " s); move target.shot_time_s";
    }
    return r;
  }

  // The usual approach: raw yaw, true target altitude (Table II).
  const estimator::TargetFix usual =
      estimator::LocateTargetUsualApproach(obs.target_bearing, R_body_from_camera, target.z());
  if (usual.status == estimator::Status::kOk) {
    r.usual.ok = true;
    r.usual_error_ned_m = usual.p_in_nav - target;
  } else {
    r.usual.reason = estimator::StatusName(usual.status);
    r.usual.message = usual.message;
  }

  // The paper's method: calibrate on the GOI, then eqs (17)-(18).
  if (obs.goi_bearings.size() < 2) {
    r.paper.reason = obs.goi_bearings.empty() ? "goi_never_in_view" : "too_few_bearings";
    r.paper.message = "the GOI is in view in " + std::to_string(obs.goi_bearings.size()) +
                      " frames; the calibration needs at least 2";
    return r;
  }
  const estimator::MeasurementNoise noise = NoiseModelFor(scenario);
  r.calibration = scenario.maneuver == scenes::Maneuver::kOverflight
                      ? estimator::CalibrateOverflight(obs.goi_bearings, R_body_from_camera, noise,
                                                       OverflightOptionsFor(scenario))
                      : estimator::CalibrateLoiter(obs.goi_bearings, R_body_from_camera, noise,
                                                   LoiterOptionsFor(scenario));
  if (r.calibration.status != estimator::Status::kOk) {
    r.paper.reason = estimator::StatusName(r.calibration.status);
    r.paper.message = r.calibration.message;
    return r;
  }
  const estimator::TargetFix fix = estimator::LocateTargetSingleShot(
      obs.target_bearing, R_body_from_camera, r.calibration.calibration);
  if (fix.status != estimator::Status::kOk) {
    r.paper.reason = estimator::StatusName(fix.status);
    r.paper.message = fix.message;
    return r;
  }
  r.paper.ok = true;
  r.paper_target_in_nav = fix.p_in_nav;
  r.paper_error_ned_m = fix.p_in_nav - target;
  // The truth of h: the GOI below the (constant) flight altitude.
  const double true_h = -scenario.flight.altitude_m - scenario.goi.p_in_nav.z();
  r.h_error_m = r.calibration.calibration.h_m - true_h;
  r.yaw_bias_error_deg =
      estimator::RadToDeg(r.calibration.calibration.yaw_bias_rad) - scenario.sensors.yaw_bias_deg;
  return r;
}

}  // namespace geoloc::harness
