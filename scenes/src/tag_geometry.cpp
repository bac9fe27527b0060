#include "geoloc/scenes/tag_geometry.h"

#include <Eigen/Dense>
#include <cmath>

#include "geoloc/geometry/rotation.h"

namespace geoloc::scenes {

TagAxes TagAxesInNav(double yaw_deg) {
  // Rotation about down by yaw (clockwise from north seen from above).
  const double a = geometry::DegToRad(yaw_deg);
  Eigen::Matrix3d yaw;
  yaw << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return {yaw * Eigen::Vector3d(0, 1, 0), yaw * Eigen::Vector3d(-1, 0, 0)};
}

std::array<Eigen::Vector3d, 4> TagCorners(const TagSpec& tag,
                                          const Eigen::Vector3d& centre_in_nav) {
  const TagAxes axes = TagAxesInNav(tag.yaw_deg);
  const double half = 0.5 * tag.size_m;
  const int cx[4] = {-1, 1, 1, -1};
  const int cy[4] = {1, 1, -1, -1};
  std::array<Eigen::Vector3d, 4> corners;
  for (int k = 0; k < 4; ++k) {
    corners[k] = centre_in_nav + half * (cx[k] * axes.right_in_nav + cy[k] * axes.down_in_nav);
  }
  return corners;
}

}  // namespace geoloc::scenes
