#include "geoloc/estimator/terrain_geolocation.h"

#include <gtest/gtest.h>

#include "geoloc_test/eigen_matchers.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

using test::IsNear;

Bearing TargetBearing(const Eigen::Vector3d& target, double yaw_bias_rad = 0.0) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const test::TruthFrame frame{0.0, {10.0, 2.0, -45.0}, {0.2, 0.03, -0.02}};
  const auto b = test::ExactBearings({frame}, Rbc, target, yaw_bias_rad);
  EXPECT_EQ(b.size(), 1u);
  return b.front();
}

TEST(TerrainGeolocation, FlatTerrainIsTheUsualApproach) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const Bearing b = TargetBearing({60.0, 15.0, 1.5}, 30.0 * M_PI / 180);
  const TargetFix usual = LocateTargetUsualApproach(b, Rbc, 1.5);
  const TargetFix terrain = LocateTargetOnTerrain(b, Rbc, FlatTerrain(1.5));
  ASSERT_EQ(usual.status, Status::kOk) << usual.message;
  ASSERT_EQ(terrain.status, Status::kOk) << terrain.message;
  EXPECT_THAT(terrain.p_in_nav, IsNear(usual.p_in_nav, 1e-9));
}

TEST(TerrainGeolocation, SlopedTerrainWithTrueYawHitsTheTarget) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  // A slope rising 1 m per 10 m north, and a bump that the ray never reaches.
  const TerrainDownFunction terrain = [](double n, double e) {
    return -0.1 * n + 0.5 * std::sin(0.05 * e);
  };
  const Eigen::Vector3d target(60.0, 15.0, terrain(60.0, 15.0));
  const Bearing b = TargetBearing(target, 0.0);
  const TargetFix fix = LocateTargetOnTerrain(b, Rbc, terrain);
  ASSERT_EQ(fix.status, Status::kOk) << fix.message;
  EXPECT_THAT(fix.p_in_nav, IsNear(target, 1e-6));
  // A terrain model reading 2 m high stops the ray early (closer to the UAV).
  TerrainRayCastOptions o;
  o.terrain_height_error_m = 2.0;
  const TargetFix high = LocateTargetOnTerrain(b, Rbc, terrain, o);
  ASSERT_EQ(high.status, Status::kOk);
  EXPECT_LT((high.p_in_nav - b.nav.p_in_nav).norm(), (target - b.nav.p_in_nav).norm());
}

TEST(TerrainGeolocation, ReportsNoIntersectionAndBadInput) {
  const Eigen::Matrix3d Rbc =
      geometry::RotationBodyFromCamera(geometry::CameraMount::kForward, M_PI / 4);
  const Bearing b = TargetBearing({60.0, 15.0, 0.0});
  TerrainRayCastOptions o;
  o.max_range_m = 20.0;  // the ground is ~70 m away
  TargetFix fix = LocateTargetOnTerrain(b, Rbc, FlatTerrain(0.0), o);
  EXPECT_EQ(fix.status, Status::kNoIntersection);
  EXPECT_TRUE(fix.p_in_nav.allFinite());
  fix = LocateTargetOnTerrain(b, Rbc, FlatTerrain(-50.0));  // UAV below the terrain
  EXPECT_EQ(fix.status, Status::kRayAboveHorizon);
  o = {};
  o.step_m = 0.0;
  EXPECT_EQ(LocateTargetOnTerrain(b, Rbc, FlatTerrain(0.0), o).status, Status::kInvalidInput);
  EXPECT_EQ(LocateTargetOnTerrain(b, Rbc, TerrainDownFunction{}).status, Status::kInvalidInput);
}

}  // namespace
}  // namespace geoloc::estimator
