#include "geoloc/harness/sources/estimator_config.h"

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/camera_pose.h"

namespace geoloc::harness {

using geometry::DegToRad;

namespace {
estimator::MeasurementNoise NoiseOf(const scenes::SensorSpec& sensors,
                                    const scenes::CameraIntrinsics& intrinsics) {
  estimator::MeasurementNoise n;
  n.sigma_north_m = sensors.sigma_horizontal_m;
  n.sigma_east_m = sensors.sigma_horizontal_m;
  n.sigma_down_m = sensors.sigma_baro_m;
  n.sigma_image_x = sensors.sigma_px / intrinsics.fx_px;
  n.sigma_image_y = sensors.sigma_px / intrinsics.fy_px;
  n.sigma_pitch_rad = geometry::DegToRad(sensors.sigma_pitch_deg);
  n.sigma_roll_rad = geometry::DegToRad(sensors.sigma_roll_deg);
  n.sigma_yaw_rad = geometry::DegToRad(sensors.sigma_yaw_deg);
  return n;
}

// A gimbal's reported pan and tilt noise; a fixed mount reports no angles.
void SetGimbalNoise(const scenes::Scenario& s, const scenes::GimbalReportSpec& report,
                    estimator::MeasurementNoise* n) {
  if (s.camera.mount != scenes::CameraMountKind::kGimbal) return;
  n->sigma_pan_rad = DegToRad(report.sigma_pan_deg);
  n->sigma_tilt_rad = DegToRad(report.sigma_tilt_deg);
}
}  // namespace

estimator::MeasurementNoise NoiseModelFor(const scenes::Scenario& s) {
  estimator::MeasurementNoise n =
      NoiseOf(s.estimator.noise_model.Applied(s.sensors), s.camera.intrinsics);
  SetGimbalNoise(s, s.estimator.noise_model.AppliedToReport(s.camera.gimbal.report), &n);
  return n;
}

estimator::MeasurementNoise TrueNoiseModelFor(const scenes::Scenario& s) {
  estimator::MeasurementNoise n = NoiseOf(s.sensors, s.camera.intrinsics);
  SetGimbalNoise(s, s.camera.gimbal.report, &n);
  return n;
}

namespace {
estimator::YawBiasWlsOptions WlsOptionsFor(const scenes::Scenario& s) {
  estimator::YawBiasWlsOptions w;
  w.linearization = s.estimator.linearization == scenes::WlsLinearization::kPaperSingle
                        ? estimator::WlsLinearization::kPaperSingle
                        : estimator::WlsLinearization::kIterated;
  w.max_iterations = s.estimator.max_wls_iterations;
  w.step_tolerance_rad = geometry::DegToRad(s.estimator.wls_step_tolerance_deg);
  return w;
}
}  // namespace

estimator::OverflightCalibrationOptions OverflightOptionsFor(const scenes::Scenario& s) {
  estimator::OverflightCalibrationOptions o;
  o.altitude.speed_mps = s.flight.speed_mps;
  o.altitude.gps_rate_hz = s.sensors.gps_rate_hz;
  o.altitude.l1 = s.estimator.l1;
  o.altitude.rectification =
      s.estimator.rectification == scenes::OverflightRectification::kMountOnly
          ? estimator::OverflightRectification::kMountOnly
          : estimator::OverflightRectification::kMeasuredAttitude;
  o.wls = WlsOptionsFor(s);
  return o;
}

estimator::LoiterCalibrationOptions LoiterOptionsFor(const scenes::Scenario& s) {
  estimator::LoiterCalibrationOptions o;
  o.altitude.speed_mps = s.flight.speed_mps;
  o.altitude.gps_rate_hz = s.sensors.gps_rate_hz;
  o.altitude.l2 = s.estimator.l2;
  o.wls = WlsOptionsFor(s);
  o.initial_yaw_bias_rad = geometry::DegToRad(s.estimator.initial_yaw_bias_deg);
  o.tolerance_rad = geometry::DegToRad(s.estimator.fixed_point_tolerance_deg);
  o.max_iterations = s.estimator.fixed_point_max_iterations;
  return o;
}

}  // namespace geoloc::harness
