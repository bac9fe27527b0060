#pragma once
// A rigid transform named for its direction, after COLMAP's Rigid3d:
// `a_from_b` maps a point given in frame b to frame a,
//   p_in_a = a_from_b * p_in_b = rotation * p_in_b + translation,
// so `translation` is b's origin in a. Composition reads right to left
// (nav_from_camera = nav_from_body * body_from_camera) and the inverse swaps
// the names (camera_from_nav = nav_from_camera.Inverse()).
// docs/conventions.md, "Frames and transforms".
#include <Eigen/Core>

namespace geoloc::geometry {

struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R_a_from_b (orthonormal)
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // b's origin in a, metres

  // p_in_a from p_in_b.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_in_b) const {
    return rotation * p_in_b + translation;
  }
  // p_in_b from p_in_a, as R^T (p_in_a - t): the form every projection uses,
  // exact for b's own origin (no R^T t rounding), and the same bits
  // wherever it is computed.
  Eigen::Vector3d InverseApply(const Eigen::Vector3d& p_in_a) const {
    return rotation.transpose() * (p_in_a - translation);
  }
  // b_from_a.
  Rigid3d Inverse() const;
};

// a_from_c = a_from_b * b_from_c.
Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c);

}  // namespace geoloc::geometry
