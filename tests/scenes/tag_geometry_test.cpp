#include "geoloc/scenes/tag_geometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace geoloc::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(TagGeometry, YawZeroIsTheSquareWithItsTopToTheNorth) {
  TagSpec tag;
  tag.size_m = 2.0;
  const Eigen::Vector3d centre(10.0, 20.0, -1.0);
  const std::array<Eigen::Vector3d, 4> c = TagCorners(tag, centre);
  // Bottom-left, bottom-right, top-right, top-left; north is +x, east +y.
  EXPECT_EQ(c[0], Eigen::Vector3d(9.0, 19.0, -1.0));
  EXPECT_EQ(c[1], Eigen::Vector3d(9.0, 21.0, -1.0));
  EXPECT_EQ(c[2], Eigen::Vector3d(11.0, 21.0, -1.0));
  EXPECT_EQ(c[3], Eigen::Vector3d(11.0, 19.0, -1.0));
  const TagAxes axes = TagAxesInNav(0.0);
  EXPECT_EQ(axes.right_in_nav, Eigen::Vector3d(0.0, 1.0, 0.0));  // east
  EXPECT_EQ(axes.down_in_nav, Eigen::Vector3d(-1.0, 0.0, 0.0));  // south
}

// At any yaw: a level square of edge size_m about the centre whose top edge
// faces the yaw's bearing (clockwise from north) and whose corners run
// counterclockwise in the image (bottom-left, bottom-right, top-right).
TEST(TagGeometry, AnyYawIsTheSquareTurnedClockwise) {
  for (const double yaw_deg : {0.0, 30.0, 90.0, 135.0, -60.0, 270.0}) {
    TagSpec tag;
    tag.size_m = 0.8;
    tag.yaw_deg = yaw_deg;
    const Eigen::Vector3d centre(-3.0, 4.0, 2.5);
    const std::array<Eigen::Vector3d, 4> c = TagCorners(tag, centre);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR((c[(k + 1) % 4] - c[k]).norm(), 0.8, 1e-12) << yaw_deg;
      EXPECT_NEAR((c[k] - centre).norm(), 0.4 * std::sqrt(2.0), 1e-12) << yaw_deg;
      EXPECT_DOUBLE_EQ(c[k].z(), 2.5);
      sum += c[k];
    }
    EXPECT_NEAR((0.25 * sum - centre).norm(), 0.0, 1e-12);
    const double a = yaw_deg * kPi / 180.0;
    const Eigen::Vector3d top = 0.5 * (c[2] + c[3]) - centre;
    EXPECT_NEAR((top - 0.4 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0)).norm(), 0.0, 1e-12)
        << yaw_deg;
    const Eigen::Vector3d right = 0.5 * (c[1] + c[2]) - centre;
    EXPECT_NEAR((right - 0.4 * Eigen::Vector3d(-std::sin(a), std::cos(a), 0.0)).norm(), 0.0, 1e-12)
        << yaw_deg;
  }
}

}  // namespace
}  // namespace geoloc::scenes
