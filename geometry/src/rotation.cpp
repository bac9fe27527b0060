#include "geoloc/geometry/rotation.h"

#include <Eigen/Geometry>
#include <cmath>

namespace geoloc::geometry {
namespace {

Eigen::Matrix3d Rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}
Eigen::Matrix3d Ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Eigen::Matrix3d Rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}
// Derivatives of the elementary rotations with respect to their angle.
Eigen::Matrix3d dRz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << -s, -c, 0, c, -s, 0, 0, 0, 0;
  return r;
}
Eigen::Matrix3d dRy(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << -s, 0, c, 0, 0, 0, -c, 0, -s;
  return r;
}
Eigen::Matrix3d dRx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 0, 0, 0, 0, -s, -c, 0, c, -s;
  return r;
}

}  // namespace

Eigen::Matrix3d RotationNavFromBody(const Attitude& a) {
  return Rz(a.yaw_rad) * Ry(a.pitch_rad) * Rx(a.roll_rad);
}

RotationNavFromBodyDerivatives RotationNavFromBodyWithDerivatives(const Attitude& a) {
  const Eigen::Matrix3d z = Rz(a.yaw_rad), y = Ry(a.pitch_rad), x = Rx(a.roll_rad);
  RotationNavFromBodyDerivatives d;
  d.R = z * y * x;
  d.d_yaw = dRz(a.yaw_rad) * y * x;
  d.d_pitch = z * dRy(a.pitch_rad) * x;
  d.d_roll = z * y * dRx(a.roll_rad);
  return d;
}

Eigen::Matrix3d RotationBodyFromCamera(CameraMount mount, double depression_rad) {
  const double cb = std::cos(depression_rad), sb = std::sin(depression_rad);
  // Columns are the camera axes expressed in the body frame (FRD).
  Eigen::Vector3d x_cam, z_cam;
  if (mount == CameraMount::kForward) {
    z_cam = {cb, 0.0, sb};    // forward, depressed by beta
    x_cam = {0.0, 1.0, 0.0};  // image right = body right
  } else {
    z_cam = {0.0, cb, sb};     // starboard, depressed by beta
    x_cam = {-1.0, 0.0, 0.0};  // image right = body aft when looking right
  }
  const Eigen::Vector3d y_cam = z_cam.cross(x_cam);
  Eigen::Matrix3d r;
  r.col(0) = x_cam;
  r.col(1) = y_cam;
  r.col(2) = z_cam;
  return r;
}

double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // in [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

double DegToRad(double deg) { return deg * M_PI / 180.0; }
double RadToDeg(double rad) { return rad * 180.0 / M_PI; }

}  // namespace geoloc::geometry
