#pragma once
// Eqs (7)-(9): the weighted least squares for gamma = [x_p, y_p, delta psi]
// from N bearings of the GOI, given the GOI's down coordinate.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/geolocation_equation.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

enum class WlsLinearization {
  kPaperSingle,  // eq (7) once, at the measured yaw, as the paper does
  kIterated,     // relinearise about psi_measured - delta psi hat (Gauss-Newton)
};
const char* WlsLinearizationName(WlsLinearization linearization);

struct YawBiasWlsOptions {
  WlsLinearization linearization = WlsLinearization::kPaperSingle;
  int max_iterations = 50;             // kIterated: cap on relinearisations
  double step_tolerance_rad = 1e-11;   // kIterated: stop when |delta psi step| is below, radians
  double max_condition_number = 1e12;  // eq (9) normal matrix is singular above this
  // Added to each A Q1 A^T + B Q2 B^T (m^2) so that noise-free data (all
  // sigma = 0) gives uniform weights instead of a division by zero.
  double covariance_floor_m2 = 1e-12;
  GeolocationEquationOptions equation;
  std::string Check() const;  // empty when valid
};

struct YawBiasWlsResult {
  Status status = Status::kOk;
  std::string message;
  Eigen::Vector2d goi_ne_m = Eigen::Vector2d::Zero();  // gamma_1 hat (north, east), metres
  double yaw_bias_rad = 0.0;                           // gamma_2 hat = delta psi hat
  // Inverse of eq (9)'s normal matrix: covariance of [x_p, y_p, delta psi]
  // under the linearised model (m^2, m rad, rad^2).
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  WlsLinearization linearization = WlsLinearization::kPaperSingle;  // which was used
  int iterations = 0;  // linearisations solved (1 for kPaperSingle)
  int bearings_used = 0;
  int bearings_rejected = 0;  // rays above the horizon, counted and skipped
};

// `initial_yaw_bias_rad` is where kIterated starts; kPaperSingle always
// linearises at the measured yaw (delta psi = 0), as eq (7) is written.
YawBiasWlsResult EstimateYawBiasWls(const std::vector<Bearing>& bearings,
                                    const Eigen::Matrix3d& R_body_from_camera,
                                    const MeasurementNoise& noise, double goi_down_m,
                                    const YawBiasWlsOptions& options,
                                    double initial_yaw_bias_rad = 0.0);

}  // namespace geoloc::estimator
