#pragma once
// The calibration stage: delta psi and h from the GOI's bearings.
//   Overflight (Sec. III-A): h from eq (11), then delta psi from eq (9).
//   Loitering (Sec. III-B): the fixed point (15)-(16) alternating eq (14)
//   and eq (9) from delta psi_0.
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/relative_altitude.h"
#include "geoloc/estimator/status.h"
#include "geoloc/estimator/yaw_bias_wls.h"

namespace geoloc::estimator {

struct OverflightCalibrationOptions {
  OverflightAltitudeOptions altitude;
  YawBiasWlsOptions wls;
  std::string Check() const;  // empty when valid
};

struct LoiterCalibrationOptions {
  LoiterAltitudeOptions altitude;
  YawBiasWlsOptions wls;
  double initial_yaw_bias_rad = 0.0;  // delta psi_0 of eq (16), radians (paper: 0)
  double tolerance_rad = 1e-3 * 3.14159265358979323846 / 180.0;  // stop when |step| < this
  int max_iterations = 30;                                       // cap on eq (16) steps
  std::string Check() const;                                     // empty when valid
};

struct CalibrationResult {
  Status status = Status::kOk;
  std::string message;
  GoiCalibration calibration;       // delta psi hat, h hat, and the GOI
  RelativeAltitudeResult altitude;  // the last altitude solve
  YawBiasWlsResult wls;             // the last eq (9) solve
  // Loitering: delta psi_k for k = 0..K and the h of each step (Table III);
  // overflight: the single value.
  std::vector<double> yaw_bias_trace_rad;
  std::vector<double> h_trace_m;
  int iterations = 0;  // eq (16) steps taken (overflight: 1)
};

CalibrationResult CalibrateOverflight(const std::vector<Bearing>& bearings,
                                      const Eigen::Matrix3d& R_body_from_camera,
                                      const MeasurementNoise& noise,
                                      const OverflightCalibrationOptions& options);

CalibrationResult CalibrateLoiter(const std::vector<Bearing>& bearings,
                                  const Eigen::Matrix3d& R_body_from_camera,
                                  const MeasurementNoise& noise,
                                  const LoiterCalibrationOptions& options);

}  // namespace geoloc::estimator
