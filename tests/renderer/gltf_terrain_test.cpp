// A glTF ground as a terrain (renderer/gltf_terrain.h): a pyramid on a
// floor written as glTF (+Y up) by the test, read back through the
// scenario's path, against the pyramid's closed form; the scene mesh's
// terrain is the same function; tags are checked on it; a mesh with no
// surface seen from above is refused.
#include "geoloc/renderer/gltf_terrain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc_test/gltf_files.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using namespace test;

double PyramidDown(double n, double e) {  // height 6 over |n|, |e| <= 4, floor at 0
  const double r = std::max(std::abs(n), std::abs(e));
  return r <= 4.0 ? -6.0 * (1.0 - r / 4.0) : 0.0;
}

scenes::Scenario OnPyramid(const std::string& dir, const std::string& tags) {
  geoloc::test::WritePyramidGltf(dir + "/pyramid.gltf", 6.0, 4.0, 30.0);
  scenes::Scenario s = scenes::LoadScenarioFromString(
      "maneuver: overflight\n"
      "camera: {mount: forward, depression_deg: 45, width_px: 160, height_px: 120, fov_deg: 30}\n"
      "flight: {path: line, altitude_m: 45, line: {start_north_m: -100, length_m: 115}}\n"
      "goi: {north_m: 10, east_m: 0}\n"
      "target: {north_m: 12, east_m: 5, shot_time_s: 20}\n"
      "world:\n"
      "  ground: {kind: gltf, gltf: pyramid.gltf}\n" +
          tags,
      "scenario.yaml");
  s.source_path = dir + "/scenario.yaml";  // the glTF resolves against it
  return s;
}

TEST(GltfTerrain, APyramidGroundIsItsHighestSurfaceThroughTheScenarioAndTheSceneMesh) {
  const std::string dir = TempDir("gltf_terrain");
  const scenes::Scenario s = OnPyramid(
      dir, "  tags:\n    - {id: 0, size_m: 1.5, north_m: 10, east_m: 0, down_m: 0, role: goi}\n");
  const scenes::Terrain t = LoadScenarioTerrain(s);
  ASSERT_EQ(t.kind(), scenes::GroundKind::kGltf);
  ASSERT_TRUE(t.has_heights());
  const SceneMesh mesh = BuildSceneMesh(s);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (int i = 0; i < 2000; ++i) {
    const double n = u(rng), e = u(rng);
    ASSERT_NEAR(t.DownAt(n, e), PyramidDown(n, e), 1e-12) << n << ", " << e;
    ASSERT_NEAR(mesh.terrain.DownAt(n, e), PyramidDown(n, e), 1e-12) << n << ", " << e;
  }
  EXPECT_TRUE(std::isnan(t.DownAt(31.0, 0.0)));  // off the floor: no ground
}

TEST(GltfTerrain, TagsAreCheckedOnTheMeshAndASurfacelessMeshIsRefused) {
  const std::string dir = TempDir("gltf_terrain_tags");
  // A clutter tag floating 0.5 m above the floor.
  scenes::Scenario s =
      OnPyramid(dir, "  tags:\n    - {id: 0, size_m: 1.5, north_m: 10, east_m: 0, down_m: -0.5}\n");
  try {
    LoadGltfTerrain(s);
    ADD_FAILURE() << "a tag off the mesh was accepted";
  } catch (const scenes::InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("scenario.yaml: world.tags[0].down_m is -0.5 m"),
                                HasSubstr("set down_m: 0")));
  }
  EXPECT_THAT(WorldErrorOf(s), HasSubstr("world.tags[0].down_m is -0.5 m"));
  // Beside the base, part of the pad under the pyramid's slope.
  s = OnPyramid(dir, "  tags:\n    - {id: 0, size_m: 1.5, north_m: 5, east_m: 0, down_m: 0}\n");
  EXPECT_THAT(WorldErrorOf(s), HasSubstr("the glTF ground rises up to"));
  // Only walls: no height anywhere.
  geoloc::test::WriteNedGltf(dir + "/wall.gltf", {{0, 0, 0}, {5, 0, 0}, {5, 0, -5}}, {0, 1, 2});
  s.world.ground.gltf = "wall.gltf";
  s.world.tags.clear();
  try {
    LoadGltfTerrain(s);
    ADD_FAILURE() << "a mesh of walls was accepted";
  } catch (const scenes::InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("wall.gltf: world.ground.gltf"),
                                HasSubstr("no ground height anywhere")));
  }
}

}  // namespace
}  // namespace geoloc::renderer
