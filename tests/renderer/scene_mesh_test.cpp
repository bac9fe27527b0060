#include "geoloc/renderer/scene_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>

#include "geoloc/renderer/embree_scene.h"
#include "geoloc/renderer/gltf_terrain.h"
#include "geoloc/scenes/heightmap_reader.h"
#include "geoloc/scenes/scenario_loader.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;
using namespace test;

// A one-quad glTF: a 2 m square at glTF y = +3 (3 m up), normal +y.
void WriteQuadGltf(const std::string& path, const std::string& image_uri) {
  const char* kBuffer =  // 4 VEC3 positions, 4 VEC2 uvs, 6 ushort indices (base64)
      "AACAvwAAQEAAAIA/AACAPwAAQEAAAIA/AACAPwAAQEAAAIC/AACAvwAAQEAAAIC/AAAAAAAAgD8AAIA/AACAPwAAgD8A"
      "AAAAAAAAAAAAAAAAAAEAAgAAAAIAAwA=";
  std::ofstream out(path);
  out << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2,
                              "material": 0}]}],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1])"
      << (image_uri.empty() ? "" : R"(, "baseColorTexture": {"index": 0})") << "}}],"
      << (image_uri.empty()
              ? ""
              : R"("textures": [{"source": 0}], "images": [{"uri": ")" + image_uri + R"("}],)")
      << R"("buffers": [{"byteLength": 92, "uri": "data:application/octet-stream;base64,)"
      << kBuffer << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                  {"buffer": 0, "byteOffset": 80, "byteLength": 12}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                 "min": [-1, 3, -1], "max": [1, 3, 1]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
}

TEST(SceneMesh, GltfModelsAreConvertedFromYUpAndPlaced) {
  const std::string dir = TempDir("gltf");
  WriteQuadGltf(dir + "/quad.gltf", "");
  scenes::Scenario s = Bundled();
  s.source_path = dir + "/scenario.yaml";  // model paths resolve against this
  s.world.tags.clear();
  s.world.models.clear();
  s.world.ground.texture = Source("assets/ground_clutter.png");
  scenes::ModelSpec m;
  m.gltf = "quad.gltf";
  m.p_in_nav = Eigen::Vector3d(10, 20, 0);
  m.scale = 2.0;
  s.world.models.push_back(m);
  EmbreeDevice device;
  const EmbreeScene world(device, std::make_shared<const SceneMesh>(BuildSceneMesh(s)));
  // glTF +y (up) is -down: the quad, scaled by 2, lies at down = -6, 4 m across.
  const RayHit hit = world.Intersect(Eigen::Vector3d(10, 20, -50), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 44.0, 1e-4);
  EXPECT_EQ(world.surface(hit.geom_id).tag_index, -1);
  EXPECT_NEAR(world.surface(hit.geom_id).factor.r, 0.5f, 1e-6);
  const RayHit beside = world.Intersect(Eigen::Vector3d(10, 22.5, -50), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(beside.hit);
  EXPECT_NEAR(beside.t, 50.0, 1e-3);  // the ground
  std::filesystem::remove_all(dir);
}

TEST(SceneMesh, BundledCrateLoadsWithItsTexture) {
  const EmbreeFrameRenderer r(Bundled(), 1);
  const auto& m = r.scenario().world.models[0];
  // The crate's top (1.2 m) seen from straight above its centre.
  const RayHit hit =
      r.scene().Intersect(m.p_in_nav + Eigen::Vector3d(0, 0, -20), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 20.0 - 1.2, 1e-4);
  EXPECT_TRUE(r.scene().surface(hit.geom_id).texture != nullptr);
}

TEST(SceneMesh, BadInputNamesTheFileAndTheField) {
  const std::string dir = TempDir("bad");
  scenes::Scenario s = Bundled();
  s.source_path = dir + "/scenario.yaml";
  s.world.models.clear();
  s.world.ground.texture = "nope.png";
  std::string e = WorldErrorOf(s);
  EXPECT_THAT(e, HasSubstr(dir + "/scenario.yaml: world.ground.texture:"));
  EXPECT_THAT(e, HasSubstr("nope.png"));

  s = Bundled();
  s.source_path = dir + "/scenario.yaml";
  s.world.ground.texture = Source("assets/ground_clutter.png");
  s.world.models[0].gltf = "broken.gltf";
  std::ofstream(dir + "/broken.gltf") << "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ oops";
  e = WorldErrorOf(s);
  EXPECT_THAT(e, HasSubstr("scenario.yaml: world.models[0].gltf:"));
  EXPECT_THAT(e, HasSubstr("broken.gltf"));

  WriteQuadGltf(dir + "/no_image.gltf", "missing.png");
  s.world.models[0].gltf = "no_image.gltf";
  e = WorldErrorOf(s);
  EXPECT_THAT(e, HasSubstr("world.models[0].gltf:"));
  EXPECT_THAT(e, HasSubstr("missing.png"));

  s = Bundled();
  s.world.tags[2].family = "tag36h12";
  e = WorldErrorOf(s);
  EXPECT_THAT(e, HasSubstr("overflight_tags.yaml: world.tags[2].family: unknown AprilTag family "
                           "'tag36h12' (known: tag16h5,"));

  s = Bundled();
  s.world.tags[3].id = 35;  // tag25h9 has 35 codes
  e = WorldErrorOf(s);
  EXPECT_THAT(
      e, HasSubstr("world.tags[3].id: id 35 is outside tag25h9, whose 35 codes are ids 0..34"));

  s = Bundled();
  s.world.tags[1].size_m = 0.0;
  EXPECT_THAT(WorldErrorOf(s), HasSubstr("world.tags[1].size_m must be > 0 (got 0)"));
  s = Bundled();
  s.camera.intrinsics.fx_px = -3.0;
  EXPECT_THAT(WorldErrorOf(s), HasSubstr("camera.fx_px must be finite and > 0 (got -3)"));
  std::filesystem::remove_all(dir);
}

// The sidecar's line of sight (SceneMesh::Occluded, double precision over
// the mesh) against Embree's occlusion rays on the same triangles: rays from
// above the crate to ground points around it, some blocked by the crate.
TEST(SceneMesh, LineOfSightAgreesWithEmbree) {
  const scenes::Scenario s = Bundled();
  const auto mesh = std::make_shared<const SceneMesh>(BuildSceneMesh(s));
  EmbreeDevice device;
  const EmbreeScene embree(device, mesh);
  const Eigen::Vector3d crate = s.world.models[0].p_in_nav;
  int blocked = 0, agree = 0, total = 0;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      const Eigen::Vector3d from =
          crate + Eigen::Vector3d(-30.0 + i * 0.37, -8.0 + j * 0.41, -25.0);
      const Eigen::Vector3d to = crate + Eigen::Vector3d(0.05 * i - 1.0, 0.05 * j - 1.0, 0.0);
      const Eigen::Vector3d d = to - from;
      const bool a = mesh->Occluded(from, d, 1.0 - 1e-4);
      const bool b = embree.Occluded(from, d, 1.0 - 1e-4);
      blocked += a;
      agree += a == b;
      ++total;
    }
  }
  EXPECT_GT(blocked, total / 10);
  EXPECT_LT(blocked, total);
  EXPECT_GE(agree, total - total / 200) << "of " << total;  // grazing edges at most
}

// The occlusion index (occlusion_bvh.h) answers as the brute force over
// every triangle: the bundled terrain (a 121 x 181 heightmap, hills, tags
// on pads) and the crate scene, on random segments from above the ground to
// points on and under it, random segments through the scene's box, axis-
// aligned and vertical ones, and various t_max.
TEST(SceneMesh, OcclusionIndexAnswersAsTheBruteForceOnRandomSegments) {
  const scenes::Scenario terrain =
      scenes::LoadScenario(Source("scenes/tags/terrain_tags.yaml"), {"world.ground.texture=\"\""});
  for (const scenes::Scenario& s : {terrain, Bundled()}) {
    const SceneMesh mesh = BuildSceneMesh(s);
    ASSERT_TRUE(mesh.occlusion_index);
    ASSERT_EQ(mesh.occlusion_index->triangle_count(), mesh.triangle_count);
    std::mt19937_64 rng(11);
    const bool map = s.world.ground.kind == scenes::GroundKind::kHeightmap;
    const double half = map ? 55.0 : 40.0;  // the map spans north -55 .. 65, east -90 .. 90
    std::uniform_real_distribution<double> n(-half + (map ? 5.0 : 0.0), half + (map ? 5.0 : 0.0));
    std::uniform_real_distribution<double> e(-half, half), up(0.5, 60.0), below(-2.0, 1.0);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int blocked = 0, total = 0;
    const auto check = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& d, double t_max) {
      const bool fast = mesh.Occluded(from, d, t_max);
      const bool slow = mesh.OccludedBruteForce(from, d, t_max);
      ASSERT_EQ(fast, slow) << "from " << from.transpose() << " d " << d.transpose() << " t_max "
                            << t_max;
      blocked += fast;
      ++total;
    };
    const auto ground = [&](double north, double east) {
      const double d = mesh.terrain.DownAt(north, east);
      return std::isnan(d) ? 0.0 : d;
    };
    for (int i = 0; i < 1500; ++i) {
      const double n0 = n(rng), e0 = e(rng), n1 = n(rng), e1 = e(rng);
      // A camera above the ground to a point on it (the sidecar's case).
      const Eigen::Vector3d from(n0, e0, ground(n0, e0) - up(rng));
      const Eigen::Vector3d to(n1, e1, ground(n1, e1) + below(rng));
      check(from, to - from, 1.0 - 1e-4);
      check(from, to - from, unit(rng));
      // Anywhere through the box, and axis-aligned: along north, along
      // east, straight down.
      const Eigen::Vector3d a(n0, e0, -up(rng) + 20.0), b(n1, e1, -up(rng) + 20.0);
      check(a, b - a, 1.0);
      check(a, Eigen::Vector3d(n1 - n0, 0, 0), 1.0);
      check(a, Eigen::Vector3d(0, e1 - e0, 0), 1.0);
      check(from, Eigen::Vector3d(0, 0, 100.0), 1.0);
    }
    EXPECT_GT(blocked, total / 10) << s.source_path;
    EXPECT_LT(blocked, total - total / 10) << s.source_path;
  }
}

// One run reads its heightmap twice, for the scene mesh and for the
// scenario's terrain (the image module's load_terrain): the file is decoded
// once, and both hold the same heights.
TEST(SceneMesh, TheHeightmapIsDecodedOnceForTheMeshAndTheScenarioTerrain) {
  const std::string dir = TempDir("decoded_once");
  const std::string map = dir + "/hill.png";  // a copy no other test has read
  std::filesystem::copy_file(Source("assets/terrain_hill.png"), map,
                             std::filesystem::copy_options::overwrite_existing);
  const scenes::Scenario s =
      scenes::LoadScenario(Source("scenes/tags/terrain_tags.yaml"), {"world.ground.file=" + map});
  const long long before = scenes::HeightmapFilesDecoded();
  const SceneMesh mesh = BuildSceneMesh(s);
  const scenes::Terrain terrain = LoadScenarioTerrain(s);
  EXPECT_EQ(scenes::HeightmapFilesDecoded() - before, 1);
  EXPECT_EQ(mesh.terrain.grid().down_m, terrain.grid().down_m);
  EXPECT_EQ(mesh.terrain.grid().rows, 181);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace geoloc::renderer
