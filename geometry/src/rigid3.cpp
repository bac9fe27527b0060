#include "geoloc/geometry/rigid3.h"

namespace geoloc::geometry {

Rigid3d Rigid3d::Inverse() const {
  Rigid3d b_from_a;
  b_from_a.rotation = rotation.transpose();
  b_from_a.translation = -(b_from_a.rotation * translation);
  return b_from_a;
}

Rigid3d operator*(const Rigid3d& a_from_b, const Rigid3d& b_from_c) {
  Rigid3d a_from_c;
  a_from_c.rotation = a_from_b.rotation * b_from_c.rotation;
  a_from_c.translation = a_from_b.rotation * b_from_c.translation + a_from_b.translation;
  return a_from_c;
}

}  // namespace geoloc::geometry
