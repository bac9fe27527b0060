#pragma once
// Measurements as the estimator sees them: the measured navigation state and
// the GOI's (or target's) undistorted normalised image coordinates. The
// paper's (x_f, y_f, f) is f * (x, y, 1) here; the scale cancels in eq (1).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/geometry/rotation.h"

namespace geoloc::estimator {

// z_1 and z_2 of eqs (4)-(5): what GPS, baro and AHRS report.
struct NavMeasurement {
  double time_s = 0.0;                                 // seconds
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // NED metres (GPS north/east, baro down)
  geometry::Attitude attitude;                         // AHRS; yaw carries the bias delta psi
};

struct Bearing {
  NavMeasurement nav;
  // Undistorted normalised image coordinates (x/z, y/z) in the camera frame.
  Eigen::Vector2d xy_image = Eigen::Vector2d::Zero();
  // The camera mount of this frame, R_body_from_camera, when it moves (a
  // gimbal: built from the REPORTED pan/tilt, docs/conventions.md "Gimbal").
  // Unset: the fixed mount every estimator function takes as its argument.
  // Every use of a mount in the estimator goes through MountOf.
  std::optional<Eigen::Matrix3d> R_body_from_camera;
};

// The mount of a bearing: its own (gimbal) or the fixed one.
inline const Eigen::Matrix3d& MountOf(const Bearing& bearing,
                                      const Eigen::Matrix3d& R_fixed_body_from_camera) {
  return bearing.R_body_from_camera ? *bearing.R_body_from_camera : R_fixed_body_from_camera;
}

// The derivatives of a gimbal mount R_body_from_camera = Rz(pan) * forward(tilt)
// (roll 0; docs/conventions.md, "Gimbal: pan and tilt") with respect to its
// pan and tilt, read off R itself. Pan turns the camera about body down,
// on the left: Rz(pan + a) = Rz(a) Rz(pan). Tilt turns it about its own
// image x axis (which the gimbal keeps in the body x-y plane), the optical
// axis towards image down: forward(tilt + b) = forward(tilt) Rx(-b). So
//   R(pan + a, tilt + b) = Rz(a) * R * Rx(-b)     (exact, any a and b)
//   dR/dpan = [e_z]x R,  dR/dtilt = -R [e_x]x.
struct GimbalMountDerivatives {
  Eigen::Matrix3d d_pan = Eigen::Matrix3d::Zero();   // dR/dpan, per radian
  Eigen::Matrix3d d_tilt = Eigen::Matrix3d::Zero();  // dR/dtilt, per radian
};
GimbalMountDerivatives GimbalMountDerivativesOf(const Eigen::Matrix3d& R_body_from_camera);
// The gimbal mount at pan + d_pan_rad, tilt + d_tilt_rad: Rz(d_pan) R Rx(-d_tilt).
Eigen::Matrix3d PerturbGimbalMount(const Eigen::Matrix3d& R_body_from_camera, double d_pan_rad,
                                   double d_tilt_rad);

// Q_1 and Q_2 of eqs (4)-(5), as independent standard deviations, and the
// white noise of a gimbal's reported angles.
struct MeasurementNoise {
  double sigma_north_m = 0.6;      // GPS north, metres
  double sigma_east_m = 0.6;       // GPS east, metres
  double sigma_down_m = 1.5;       // baro, metres
  double sigma_image_x = 1e-3;     // normalised image x (sigma_px / fx), unitless
  double sigma_image_y = 1e-3;     // normalised image y (sigma_px / fy), unitless
  double sigma_pitch_rad = 0.087;  // AHRS pitch, radians
  double sigma_roll_rad = 0.087;   // AHRS roll, radians
  double sigma_yaw_rad = 0.087;    // AHRS yaw white noise (Q_2), radians
  // A gimbal's reported pan and tilt (camera.gimbal.report): white noise on
  // the angles a bearing's own R_body_from_camera is built from. Only a
  // bearing that carries its mount (Bearing::R_body_from_camera) takes it,
  // through the mount's Jacobians (GimbalMountDerivatives); a fixed mount
  // has no angles to be wrong. 0 (the default): the reported angles are
  // taken as exact. Radians.
  double sigma_pan_rad = 0.0;
  double sigma_tilt_rad = 0.0;

  std::string Check() const;  // empty when valid
  // Q_1 = diag over y_1 = [x_v, y_v, z_v, x_f, y_f, theta, phi].
  Eigen::Matrix<double, 7, 7> Q1() const;
  double Q2() const { return sigma_yaw_rad * sigma_yaw_rad; }
  // diag(sigma_pan^2, sigma_tilt^2), the covariance of a gimbal bearing's
  // [pan, tilt] report, rad^2.
  Eigen::Matrix2d QGimbal() const;
  // Whether QGimbal is not zero: only then do the estimators add its terms,
  // so a model without gimbal noise gives the bits it gave before.
  bool HasGimbalNoise() const { return sigma_pan_rad > 0.0 || sigma_tilt_rad > 0.0; }
};

// Whether a bearing's equation error takes the gimbal report noise: it
// carries its own (gimbal) mount and the model has that noise.
inline bool TakesGimbalNoise(const Bearing& bearing, const MeasurementNoise& noise) {
  return bearing.R_body_from_camera.has_value() && noise.HasGimbalNoise();
}

// What every calibration (overflight or loiter) hands to target geolocation.
struct GoiCalibration {
  double yaw_bias_rad = 0.0;      // delta psi hat
  double h_m = 0.0;               // h hat = z_p - z_v, paper sign (negative below the UAV)
  double reference_down_m = 0.0;  // the UAV down coordinate h is measured from
  Eigen::Vector2d goi_ne_m = Eigen::Vector2d::Zero();  // gamma_1 hat: GOI north, east
  // GOI down coordinate implied by h: z_p = z_v + h in the paper's up axis.
  double goi_down_m() const { return reference_down_m - h_m; }
};

}  // namespace geoloc::estimator
