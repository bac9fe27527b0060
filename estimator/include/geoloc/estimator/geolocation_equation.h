#pragma once
// Eq (1)/(3): the GOI's horizontal position F from one bearing, and its
// linearisation eq (7): A_k = dF/dy_1, B_k = dF/dy_2.
#include <Eigen/Core>
#include <string>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

// The bearing's ray C_b^n R_body_from_camera (x, y, 1) in NED (not normalised),
// with the yaw corrected by `yaw_bias_rad` (psi = psi_measured - delta psi).
Eigen::Vector3d RayInNav(const Bearing& bearing, const Eigen::Matrix3d& R_body_from_camera,
                         double yaw_bias_rad = 0.0);

struct GeolocationEquationOptions {
  // Rays whose depression below the horizon is smaller than this do not meet
  // the ground plane usefully (eq (1)'s denominator -> 0). Radians.
  double min_ray_depression_rad = 0.5 * 3.14159265358979323846 / 180.0;
  std::string Check() const;  // empty when valid
};

struct GeolocationLinearization {
  Status status = Status::kOk;
  std::string message;
  Eigen::Vector2d F = Eigen::Vector2d::Zero();  // eq (1): [x_p, y_p] (north, east), metres
  // eq (7) A_k: columns d/d[x_v, y_v, z_v, x_f, y_f, theta, phi] (z_v = down,
  // x_f, y_f = normalised image coordinates).
  Eigen::Matrix<double, 2, 7> A = Eigen::Matrix<double, 2, 7>::Zero();
  Eigen::Vector2d B = Eigen::Vector2d::Zero();  // eq (7) B_k = dF/dpsi, metres/radian
  // dF/d[pan, tilt] of a bearing that carries its own (gimbal) mount,
  // metres/radian: eq (7)'s linearisation in the reported gimbal angles,
  // which y_1 does not hold. Zero for the fixed mount.
  Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
};

// Evaluates eq (1) for a GOI at down coordinate `goi_down_m`, with the yaw
// taken as psi_measured - yaw_bias_rad, and its Jacobians A_k and B_k there.
// Failures: kInvalidInput (options.Check()), kRayAboveHorizon.
GeolocationLinearization LinearizeGeolocation(const Bearing& bearing,
                                              const Eigen::Matrix3d& R_body_from_camera,
                                              double goi_down_m, double yaw_bias_rad,
                                              const GeolocationEquationOptions& options = {});

}  // namespace geoloc::estimator
