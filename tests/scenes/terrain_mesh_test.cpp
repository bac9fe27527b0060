// The height function of a mesh ground (scenes/terrain_mesh.h) against
// analytic shapes (a tilted quad, a pyramid standing on a larger floor) and
// against a second method (every triangle scanned, the segment sampled),
// and the terrain it makes (Terrain::FromMesh): tag checks, line of sight.
#include "geoloc/scenes/terrain_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "geoloc/scenes/terrain.h"
#include "geoloc/scenes/terrain_line_of_sight.h"

namespace geoloc::scenes {
namespace {

using ::testing::HasSubstr;

// The pyramid of tests/support/geoloc_test/gltf_files.h: height 6 over
// |n|, |e| <= 4, on a floor at down 0 over |n|, |e| <= 10.
TerrainMesh Pyramid() {
  const double b = 4.0, f = 10.0;
  return TerrainMesh({{0, 0, -6},
                      {b, b, 0},
                      {b, -b, 0},
                      {-b, -b, 0},
                      {-b, b, 0},
                      {f, f, 0},
                      {f, -f, 0},
                      {-f, -f, 0},
                      {-f, f, 0}},
                     {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 5, 6, 7, 5, 7, 8});
}

double PyramidDown(double n, double e) {
  const double r = std::max(std::abs(n), std::abs(e));
  return r <= 4.0 ? -6.0 * (1.0 - r / 4.0) : 0.0;
}

TEST(TerrainMesh, ATiltedQuadIsItsPlaneAndNothingOffIt) {
  // Down = 1 + 0.2 n - 0.5 e over [-3, 5] x [-2, 7], two triangles.
  const auto down = [](double n, double e) { return 1.0 + 0.2 * n - 0.5 * e; };
  const TerrainMesh m(
      {{-3, -2, down(-3, -2)}, {5, -2, down(5, -2)}, {5, 7, down(5, 7)}, {-3, 7, down(-3, 7)}},
      {0, 1, 2, 0, 2, 3});
  EXPECT_EQ(m.triangle_count(), 2u);
  for (double n = -3.0; n <= 5.0; n += 0.37) {
    for (double e = -2.0; e <= 7.0; e += 0.41) {
      const auto d = m.DownAt(n, e);
      ASSERT_TRUE(d) << n << ", " << e;
      EXPECT_NEAR(*d, down(n, e), 1e-12);
    }
  }
  EXPECT_FALSE(m.DownAt(-3.01, 0.0));
  EXPECT_FALSE(m.DownAt(0.0, 7.01));
  EXPECT_FALSE(m.DownAt(std::nan(""), 0.0));
  // The highest point over a square is its uphill corner (down falls as e grows).
  EXPECT_NEAR(*m.HighestDownOver(1.0, 2.0, 0.5), down(0.5, 2.5), 1e-12);
}

TEST(TerrainMesh, APyramidOnAFloorIsTheHighestSurfaceEverywhere) {
  const TerrainMesh m = Pyramid();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int i = 0; i < 2000; ++i) {
    const double n = u(rng), e = u(rng);
    ASSERT_NEAR(*m.DownAt(n, e), PyramidDown(n, e), 1e-12) << n << ", " << e;
  }
  EXPECT_NEAR(*m.DownAt(0, 0), -6.0, 1e-12);  // the apex, on four triangles' corner
  EXPECT_NEAR(*m.DownAt(4, 2), 0.0, 1e-12);   // the base edge
  EXPECT_FALSE(m.DownAt(10.5, 0));
  // Over squares: the point nearest the apex, max(|n|, |e|) smallest.
  EXPECT_NEAR(*m.HighestDownOver(0, 0, 1), -6.0, 1e-12);
  EXPECT_NEAR(*m.HighestDownOver(3, 1, 0.5), PyramidDown(2.5, 0.5), 1e-12);
  EXPECT_NEAR(*m.HighestDownOver(7, 7, 1), 0.0, 1e-12);
  EXPECT_FALSE(m.HighestDownOver(20, 20, 1));
  // A wall (edge-on from above) adds no footprint; an index out of range is refused.
  const TerrainMesh wall({{0, 0, 0}, {1, 0, 0}, {1, 0, -5}}, {0, 1, 2});
  EXPECT_EQ(wall.triangle_count(), 0u);
  EXPECT_FALSE(wall.DownAt(0.5, 0.0));
  EXPECT_THROW(TerrainMesh({{0, 0, 0}}, {0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(TerrainMesh({{0, 0, std::nan("")}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 2}),
               std::invalid_argument);
}

// A second method: the highest surface by scanning every triangle, on a
// random mesh of overlapping triangles (large and small, sloped every way),
// against the grid index's answer.
TEST(TerrainMesh, TheGridIndexAnswersAsAScanOfEveryTriangle) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> c(-50.0, 50.0), d(-10.0, 10.0), size(0.2, 30.0);
  std::vector<Eigen::Vector3d> v;
  std::vector<std::uint32_t> idx;
  for (int t = 0; t < 600; ++t) {
    const Eigen::Vector3d centre(c(rng), c(rng), d(rng));
    const double s = size(rng);
    for (int k = 0; k < 3; ++k) {
      v.push_back(centre + Eigen::Vector3d(s * (c(rng) / 50.0), s * (c(rng) / 50.0), d(rng)));
      idx.push_back(static_cast<std::uint32_t>(v.size() - 1));
    }
  }
  const TerrainMesh m(v, idx);
  EXPECT_GT(m.cells_north() * m.cells_east(), 50);
  std::uniform_real_distribution<double> q(-60.0, 60.0);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const double n = q(rng), e = q(rng);
    std::optional<double> scan;
    for (size_t t = 0; t < idx.size(); t += 3) {
      const Eigen::Vector3d &a = v[idx[t]], &b = v[idx[t + 1]], &p = v[idx[t + 2]];
      const double det = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
      if (std::abs(det) < 1e-9) continue;
      const double l1 = ((n - a.x()) * (p.y() - a.y()) - (e - a.y()) * (p.x() - a.x())) / det;
      const double l2 = ((b.x() - a.x()) * (e - a.y()) - (b.y() - a.y()) * (n - a.x())) / det;
      if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
      const double down = a.z() + l1 * (b.z() - a.z()) + l2 * (p.z() - a.z());
      if (!scan || down < *scan) scan = down;
    }
    const auto fast = m.DownAt(n, e);
    ASSERT_EQ(fast.has_value(), scan.has_value()) << n << ", " << e;
    if (scan) {
      ++hits;
      EXPECT_NEAR(*fast, *scan, 1e-9);
    }
  }
  EXPECT_GT(hits, 1000);
}

TEST(TerrainMesh, LineOfSightOverThePyramidIsExact) {
  const Terrain t = Terrain::FromMesh(std::make_shared<const TerrainMesh>(Pyramid()));
  ASSERT_TRUE(t.has_heights());
  EXPECT_NEAR(t.DownAt(2, -1), PyramidDown(2, -1), 1e-12);
  EXPECT_TRUE(std::isnan(t.DownAt(30, 0)));
  // From (-10, 0) at height h to the floor point (10, 0, 0) over the apex:
  // the sight line is h (10 - n) / 20 up at north n, the apex 6 up at n = 0:
  // hidden iff 6 > h / 2, by 6 - h / 2.
  for (double h = 2.0; h <= 20.0; h += 0.5) {
    const auto block = TerrainObstructs(t, Eigen::Vector3d(-10, 0, -h), Eigen::Vector3d(10, 0, 0));
    if (6.0 - h / 2 > 1e-3) {
      ASSERT_TRUE(block) << h;
      EXPECT_NEAR(block->above_sight_m, 6.0 - h / 2, 1e-9);
      EXPECT_NEAR(block->ground_in_nav.x(), 0.0, 1e-9);
      EXPECT_NEAR(block->ground_in_nav.z(), -6.0, 1e-9);
    } else {
      EXPECT_FALSE(block) << h;
    }
  }
  // Random segments against dense sampling of DownAt.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> c(-12.0, 12.0), z(-9.0, 1.0);
  int blocked = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d a(c(rng), c(rng), z(rng)), b(c(rng), c(rng), z(rng));
    TerrainSightOptions any;
    any.tolerance_m = 0.0;
    const auto exact = TerrainObstructs(t, a, b, any);
    double sampled = -1e30;
    for (int k = 0; k <= 20000; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 20000.0);
      const double g = t.DownAt(p.x(), p.y());
      if (!std::isnan(g)) sampled = std::max(sampled, p.z() - g);
    }
    const double slack = 3.0 * (b - a).norm() / 20000.0;  // slopes here are at most 1.5
    if (exact) {
      ++blocked;
      EXPECT_GE(exact->above_sight_m, sampled - 1e-9) << i;
      EXPECT_LE(exact->above_sight_m, sampled + slack) << i;
    } else {
      EXPECT_LE(sampled, 1e-9) << i;
    }
  }
  EXPECT_GT(blocked, 30);
}

TEST(TerrainMesh, TagsMustSitOnTheMeshUnburied) {
  const Terrain t = Terrain::FromMesh(std::make_shared<const TerrainMesh>(Pyramid()));
  TagSpec tag;
  tag.size_m = 1.0;                         // pad half-width 1.6 m
  tag.p_in_nav = Eigen::Vector3d(7, 0, 0);  // on the floor, 3 m from the base
  EXPECT_EQ(CheckTagsOnTerrain({tag}, t), "");
  tag.p_in_nav.z() = -0.5;  // floating
  EXPECT_THAT(CheckTagsOnTerrain({tag}, t),
              HasSubstr("world.tags[0].down_m is -0.5 m but the terrain under its centre"));
  // On the floor beside the base: the pyramid rises within the pad.
  tag.p_in_nav = Eigen::Vector3d(5, 0, 0);
  EXPECT_THAT(CheckTagsOnTerrain({tag}, t),
              HasSubstr("the glTF ground rises up to " +
                        std::to_string(6.0 * (1.0 - 3.4 / 4.0)).substr(0, 3)));
  // Off the floor's edge.
  tag.p_in_nav = Eigen::Vector3d(9.5, 0, 0);
  EXPECT_THAT(CheckTagsOnTerrain({tag}, t), HasSubstr("leaves the glTF ground's mesh"));
}

}  // namespace
}  // namespace geoloc::scenes
