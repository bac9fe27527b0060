#include "geoloc/estimator/calibration.h"

#include <cmath>
#include <sstream>

namespace geoloc::estimator {

std::string OverflightCalibrationOptions::Check() const {
  if (std::string bad = altitude.Check(); !bad.empty()) return bad;
  return wls.Check();
}

std::string LoiterCalibrationOptions::Check() const {
  if (std::string bad = altitude.Check(); !bad.empty()) return bad;
  if (std::string bad = wls.Check(); !bad.empty()) return bad;
  if (!std::isfinite(initial_yaw_bias_rad)) {
    return "LoiterCalibrationOptions.initial_yaw_bias_rad must be finite";
  }
  if (!(tolerance_rad > 0.0)) return "LoiterCalibrationOptions.tolerance_rad must be > 0";
  if (max_iterations < 1) return "LoiterCalibrationOptions.max_iterations must be >= 1";
  return "";
}

namespace {

void Fail(CalibrationResult& r, Status status, const std::string& stage,
          const std::string& message) {
  r.status = status;
  r.message = stage + ": " + message;
}

void Accept(CalibrationResult& r) {
  r.calibration.yaw_bias_rad = r.wls.yaw_bias_rad;
  r.calibration.h_m = r.altitude.h_m;
  r.calibration.reference_down_m = r.altitude.reference_down_m;
  r.calibration.goi_ne_m = r.wls.goi_ne_m;
}

}  // namespace

CalibrationResult CalibrateOverflight(const std::vector<Bearing>& bearings,
                                      const Eigen::Matrix3d& R_body_from_camera,
                                      const MeasurementNoise& noise,
                                      const OverflightCalibrationOptions& options) {
  CalibrationResult r;
  if (const std::string bad = options.Check(); !bad.empty()) {
    Fail(r, Status::kInvalidInput, "overflight calibration", bad);
    return r;
  }
  r.altitude = EstimateOverflightAltitude(bearings, R_body_from_camera, options.altitude);
  if (r.altitude.status != Status::kOk) {
    Fail(r, r.altitude.status, "overflight altitude, eq (11)", r.altitude.message);
    return r;
  }
  // "Inserting h-bar into (9)": the GOI lies h below the reference altitude.
  const double goi_down = r.altitude.reference_down_m - r.altitude.h_m;
  r.wls = EstimateYawBiasWls(bearings, R_body_from_camera, noise, goi_down, options.wls);
  r.iterations = 1;
  r.yaw_bias_trace_rad = {r.wls.yaw_bias_rad};
  r.h_trace_m = {r.altitude.h_m};
  if (r.wls.status != Status::kOk) {
    Fail(r, r.wls.status, "yaw bias, eq (9)", r.wls.message);
    return r;
  }
  Accept(r);
  return r;
}

CalibrationResult CalibrateLoiter(const std::vector<Bearing>& bearings,
                                  const Eigen::Matrix3d& R_body_from_camera,
                                  const MeasurementNoise& noise,
                                  const LoiterCalibrationOptions& options) {
  CalibrationResult r;
  if (const std::string bad = options.Check(); !bad.empty()) {
    Fail(r, Status::kInvalidInput, "loiter calibration", bad);
    return r;
  }
  double yaw_bias = options.initial_yaw_bias_rad;
  r.yaw_bias_trace_rad.push_back(yaw_bias);
  for (int k = 1; k <= options.max_iterations; ++k) {
    // g(delta psi_k) of eq (15): h from eq (14) with the current bias, then
    // delta psi from eq (9) with that h.
    r.altitude = EstimateLoiterAltitude(bearings, R_body_from_camera, yaw_bias, options.altitude);
    if (r.altitude.status != Status::kOk) {
      Fail(r, r.altitude.status, "loiter altitude, eq (14), step " + std::to_string(k),
           r.altitude.message);
      return r;
    }
    const double goi_down = r.altitude.reference_down_m - r.altitude.h_m;
    r.wls =
        EstimateYawBiasWls(bearings, R_body_from_camera, noise, goi_down, options.wls, yaw_bias);
    if (r.wls.status != Status::kOk) {
      Fail(r, r.wls.status, "yaw bias, eq (9), step " + std::to_string(k), r.wls.message);
      return r;
    }
    const double step = r.wls.yaw_bias_rad - yaw_bias;
    yaw_bias = r.wls.yaw_bias_rad;
    r.iterations = k;
    r.yaw_bias_trace_rad.push_back(yaw_bias);
    r.h_trace_m.push_back(r.altitude.h_m);
    if (std::abs(step) < options.tolerance_rad) {
      // Report the h that belongs to the converged delta psi (one more eq (14)).
      r.altitude = EstimateLoiterAltitude(bearings, R_body_from_camera, yaw_bias, options.altitude);
      if (r.altitude.status != Status::kOk) {
        Fail(r, r.altitude.status, "loiter altitude, eq (14), final", r.altitude.message);
        return r;
      }
      Accept(r);
      return r;
    }
  }
  std::ostringstream m;
  m << "the fixed point (16) did not converge in " << options.max_iterations
    << " steps (last delta psi " << yaw_bias * 180.0 / M_PI << " deg, last step above "
    << options.tolerance_rad * 180.0 / M_PI << " deg)";
  Fail(r, Status::kNoConvergence, "loiter calibration", m.str());
  return r;
}

}  // namespace geoloc::estimator
