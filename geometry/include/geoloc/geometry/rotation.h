#pragma once
// The rotation conventions of Geoloc, written once (docs/conventions.md):
//   navigation frame n: local NED;  body frame b: FRD;
//   C_b^n = R_nav_from_body = Rz(yaw) * Ry(pitch) * Rx(roll)  (ZYX Euler,
//   Titterton & Weston, the paper's ref. [25]); yaw clockwise from north.
//   camera frame c: x right, y down, z optical axis (OpenCV).
#include <Eigen/Core>

namespace geoloc::geometry {

struct Attitude {
  double yaw_rad = 0.0;    // psi: heading, clockwise from north
  double pitch_rad = 0.0;  // theta: nose up positive
  double roll_rad = 0.0;   // phi: right wing down positive
};

// C_b^n of the paper.
Eigen::Matrix3d RotationNavFromBody(const Attitude& attitude);

// C_b^n and its partial derivatives, for the Jacobians of eq (7).
struct RotationNavFromBodyDerivatives {
  Eigen::Matrix3d R;        // C_b^n
  Eigen::Matrix3d d_yaw;    // dC/dpsi
  Eigen::Matrix3d d_pitch;  // dC/dtheta
  Eigen::Matrix3d d_roll;   // dC/dphi
};
RotationNavFromBodyDerivatives RotationNavFromBodyWithDerivatives(const Attitude& attitude);

enum class CameraMount {
  kForward,  // optical axis along body x, depressed by beta (overflight, Table I)
  kSide,     // optical axis along body y (starboard), depressed by beta (loiter)
};

// R_body_from_camera for a camera on `mount` whose optical axis is depressed
// by `depression_rad` (beta) below the body x-y plane. Image x stays
// horizontal in the body frame; image y points down-ish.
Eigen::Matrix3d RotationBodyFromCamera(CameraMount mount, double depression_rad);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

double DegToRad(double deg);
double RadToDeg(double rad);

}  // namespace geoloc::geometry
