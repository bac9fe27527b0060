// The terrain line of sight (scenes/terrain_line_of_sight.h) against closed
// forms (a tent-shaped ridge a heightmap holds exactly, planes with the
// camera above and below them) and against a second method: the ground's
// rise above random segments over a random heightmap sampled densely.
#include "geoloc/scenes/terrain_line_of_sight.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace geoloc::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A heightmap of up(north) = max(0, H (1 - |north - ridge| / half_width)),
// 1 m between samples, rows at whole north metres: every kink of the tent
// lies on a row, so the drawn triangles hold it exactly.
Terrain Ridge(double ridge_north_m, double height_m, double half_width_m) {
  HeightGrid g;
  g.rows = 241;  // north 120 .. -120
  g.cols = 21;   // east -10 .. 10
  g.resolution_m = 1.0;
  g.down_m.resize(static_cast<size_t>(g.rows) * g.cols);
  for (int r = 0; r < g.rows; ++r) {
    const double up =
        std::max(0.0, height_m * (1.0 - std::abs(g.NorthOf(r) - ridge_north_m) / half_width_m));
    for (int c = 0; c < g.cols; ++c) g.down_m[static_cast<size_t>(r) * g.cols + c] = -up;
  }
  return Terrain::FromGrid(std::move(g));
}

TEST(TerrainLineOfSight, RidgeHidesAPointExactlyWhenItsPeakRisesAboveTheSightLine) {
  // From (n, 0) at 45 m up to the ground point (0, 0, 0), the sight line is
  // 45 n_r / n above the ground at the peak's north n_r = -20; the ridge,
  // 15 m high, stands above it by 15 - 45 * 20 / -n: hidden iff n < -60.
  const Terrain t = Ridge(-20.0, 15.0, 10.0);
  for (double n = -110.0; n <= -31.0; n += 0.5) {
    const auto block = TerrainObstructs(t, Eigen::Vector3d(n, 0.0, -45.0), Eigen::Vector3d::Zero());
    const double rise = 15.0 - 45.0 * 20.0 / -n;
    if (rise > 1e-3) {
      ASSERT_TRUE(block) << "camera at north " << n;
      EXPECT_NEAR(block->above_sight_m, rise, 1e-9);
      EXPECT_NEAR(block->ground_in_nav.x(), -20.0, 1e-9);
      EXPECT_NEAR(block->ground_in_nav.y(), 0.0, 1e-12);
      EXPECT_NEAR(block->ground_in_nav.z(), -15.0, 1e-9);
      EXPECT_NEAR(block->fraction, (-20.0 - n) / -n, 1e-12);
    } else {
      EXPECT_FALSE(block) << "camera at north " << n << ": " << block->above_sight_m;
    }
  }
  // The same segment backwards, and one off the ridge's axis (the ridge is
  // the same at every east): hidden or not alike.
  EXPECT_TRUE(TerrainObstructs(t, Eigen::Vector3d::Zero(), Eigen::Vector3d(-80.0, 0.0, -45.0)));
  EXPECT_TRUE(TerrainObstructs(t, Eigen::Vector3d(0.0, 7.0, 0.0), Eigen::Vector3d(-80, -9, -45)));
  EXPECT_FALSE(TerrainObstructs(t, Eigen::Vector3d(0.0, 7.0, 0.0), Eigen::Vector3d(-50, -9, -45)));
}

TEST(TerrainLineOfSight, NoGroundOffTheMapAndTheToleranceLetsAGrazingLineThrough) {
  const Terrain t = Ridge(-20.0, 15.0, 10.0);
  // East 30: off the map (east -10 .. 10), though "below" the ridge's height.
  EXPECT_FALSE(TerrainObstructs(t, Eigen::Vector3d(-80, 30, -1), Eigen::Vector3d(0, 30, 0)));
  // A segment entering the map from outside is tested where it is over it.
  EXPECT_TRUE(TerrainObstructs(t, Eigen::Vector3d(-20, 40, -1), Eigen::Vector3d(-20, -40, -1)));
  // A line along the level ground south of the ridge touches it everywhere:
  // not blocked; 2 mm under it is, unless the tolerance is larger.
  EXPECT_FALSE(TerrainObstructs(t, Eigen::Vector3d(-100, 0, 0), Eigen::Vector3d(-40, 0, 0)));
  EXPECT_TRUE(TerrainObstructs(t, Eigen::Vector3d(-100, 0, 0.002), Eigen::Vector3d(-40, 0, 0.002)));
  TerrainSightOptions loose;
  loose.tolerance_m = 0.003;
  EXPECT_FALSE(
      TerrainObstructs(t, Eigen::Vector3d(-100, 0, 0.002), Eigen::Vector3d(-40, 0, 0.002), loose));
  // Along the ridge's crest, east-west, 1 cm below it: the whole segment.
  EXPECT_TRUE(
      TerrainObstructs(t, Eigen::Vector3d(-20, -9, -14.99), Eigen::Vector3d(-20, 9, -14.99)));
}

TEST(TerrainLineOfSight, PlanesBlockOnlyACameraBelowThem) {
  GroundSpec plane;
  plane.down_m = 0.0;
  const Terrain flat = Terrain::FromGround(plane);
  EXPECT_FALSE(TerrainObstructs(flat, Eigen::Vector3d(-80, 3, -45), Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(TerrainObstructs(flat, Eigen::Vector3d(-80, 3, 2), Eigen::Vector3d(0, 0, 0)));
  // A tilted plane rising to the south, down = 0.9 north: a camera 45 m up
  // is below it south of north -50; the ground above it there is
  // 45 + 0.9 n metres (the segment's worst point is the camera's end).
  GroundSpec tilted;
  tilted.kind = GroundKind::kTiltedPlane;
  tilted.slope_deg = std::atan(0.9) * 180.0 / kPi;
  tilted.aspect_deg = 0.0;  // downhill towards north
  const Terrain slope = Terrain::FromGround(tilted);
  for (double n = -70.0; n <= -30.0; n += 1.0) {
    const auto block =
        TerrainObstructs(slope, Eigen::Vector3d(n, 0.0, -45.0), Eigen::Vector3d::Zero());
    if (n < -50.0) {
      ASSERT_TRUE(block) << n;
      EXPECT_NEAR(block->above_sight_m, -45.0 - 0.9 * n, 1e-9);
      EXPECT_EQ(block->fraction, 0.0);
    } else {
      EXPECT_FALSE(block) << n;
    }
  }
}

// A second method: the ground's rise above the segment sampled at 20000
// points (the piecewise-linear rise changes by at most its slope times the
// step between samples) against the exact crossing-by-crossing maximum.
TEST(TerrainLineOfSight, ExactMaximumAgreesWithDenseSamplingOnRandomSegments) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> height(-6.0, 6.0);
  HeightGrid g;
  g.rows = 17;
  g.cols = 23;
  g.resolution_m = 2.5;
  g.centre_north_m = 3.0;
  g.centre_east_m = -4.0;
  for (int i = 0; i < g.rows * g.cols; ++i) g.down_m.push_back(height(rng));
  const Terrain t = Terrain::FromGrid(g);
  std::uniform_real_distribution<double> north(-30.0, 36.0), east(-38.0, 30.0), down(-8.0, 4.0);
  int blocked = 0, clear = 0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d a(north(rng), east(rng), down(rng)), b(north(rng), east(rng), down(rng));
    TerrainSightOptions any;
    any.tolerance_m = 0.0;
    const auto exact = TerrainObstructs(t, a, b, any);
    double sampled = -std::numeric_limits<double>::infinity();
    const int n = 20000;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / n);
      const double ground = t.DownAt(p.x(), p.y());
      if (!std::isnan(ground)) sampled = std::max(sampled, p.z() - ground);
    }
    // Slopes here are at most 12 m over 2.5 m; a step is |b - a| / 20000.
    const double slack = (12.0 / 2.5 + 1.0) * (b - a).norm() / n * 2.0;
    if (exact) {
      ++blocked;
      EXPECT_GE(exact->above_sight_m, sampled - 1e-9) << i;
      EXPECT_LE(exact->above_sight_m, sampled + slack) << i;
      // The worst point is on the ground, under the segment at `fraction`
      // (on the map's edge it may lie outside by a rounding: clamped there).
      const Eigen::Vector3d p = a + exact->fraction * (b - a);
      const double x = (p.y() - g.EastOf(0)) / g.resolution_m;
      const double y = (g.NorthOf(0) - p.x()) / g.resolution_m;
      ASSERT_TRUE(x > -1e-9 && y > -1e-9 && x < g.cols - 1 + 1e-9 && y < g.rows - 1 + 1e-9) << i;
      EXPECT_NEAR(exact->ground_in_nav.z(), g.DownAtGrid(x, y), 1e-9);
      EXPECT_NEAR(p.z() - exact->ground_in_nav.z(), exact->above_sight_m, 1e-9);
    } else {
      ++clear;
      EXPECT_LE(sampled, 1e-9) << i;
    }
  }
  EXPECT_GT(blocked, 40);
  EXPECT_GT(clear, 40);
}

TEST(TerrainLineOfSight, NonFiniteEndsAreRefusedAndAGltfGroundHidesNothing) {
  const Terrain t = Ridge(0.0, 5.0, 5.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TerrainObstructs(t, Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  TerrainSightOptions bad;
  bad.tolerance_m = -1.0;
  EXPECT_THROW(TerrainObstructs(t, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), bad),
               std::invalid_argument);
  GroundSpec gltf;
  gltf.kind = GroundKind::kGltf;
  EXPECT_FALSE(TerrainObstructs(Terrain::FromGround(gltf), Eigen::Vector3d(0, 0, 5),
                                Eigen::Vector3d(10, 0, 5)));
}

}  // namespace
}  // namespace geoloc::scenes
