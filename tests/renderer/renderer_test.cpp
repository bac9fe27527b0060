// The renderer end to end on small images: determinism, sidecars, glTF
// loading and axes, motion blur, texture filtering and bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "geoloc/harness/apriltag_detector.h"
#include "geoloc/renderer/scenario_renderer.h"
#include "geoloc/renderer/texture.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::renderer {
namespace {

using ::testing::HasSubstr;

std::string Source(const std::string& rel) { return std::string(GEOLOC_SOURCE_DIR) + "/" + rel; }

// The bundled scenario, made small.
scenes::Scenario Bundled(std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"camera.width_px=160", "camera.height_px=120"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return scenes::LoadScenario(Source("scenes/tags/overflight_tags.yaml"), sets);
}

std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_renderer_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string WorldErrorOf(const scenes::Scenario& s) {
  try {
    ScenarioRenderer r(s, 1);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Renderer, SameSeedSameBytesWithOneAndTwoThreads) {
  const scenes::Scenario s = Bundled({"render.motion_blur=true", "render.exposure_time_s=0.02"});
  const std::string dir = TempDir("determinism");
  std::string bytes[2];
  for (int threads : {1, 2}) {
    const ScenarioRenderer r(s, threads);
    const RenderedFrame frame = r.Render(110);
    const std::string path = dir + "/t" + std::to_string(threads) + ".png";
    WritePng(path, frame.image);
    bytes[threads - 1] = Slurp(path);
  }
  EXPECT_FALSE(bytes[0].empty());
  EXPECT_EQ(bytes[0], bytes[1]);
  // Another seed gives other noise.
  const ScenarioRenderer other(Bundled({"render.seed=2"}), 2);
  const ScenarioRenderer same(Bundled(), 2);
  EXPECT_NE(other.Render(110).image.pixels, same.Render(110).image.pixels);
  std::filesystem::remove_all(dir);
}

// The AVX2 kernels of the packet path (hits, footprints, texture filter)
// give the portable kernels' bits: the same film either way, with the crate
// and its shadow in view and with 4 samples a pixel.
TEST(Renderer, SimdAndPortableKernelsGiveTheSameFilm) {
  int compared = 0;
  // 160 px: whole packets of 16; 150 px: a partial packet at each row's end.
  for (const char* width : {"camera.width_px=160", "camera.width_px=150"}) {
    const ScenarioRenderer r(Bundled({width}), 2);
    RenderOptions portable_options;
    portable_options.threads = 2;
    portable_options.simd = false;
    const Renderer portable(r.world(), r.camera(), r.integrator(), portable_options);
    for (int frame : {70, 100}) {
      const std::vector<CameraPose> poses = SamplePoses(r.scenario(), frame);
      const Film a = r.renderer().Render(poses);
      const Film b = portable.Render(poses);
      ASSERT_EQ(a.width(), b.width());
      ASSERT_EQ(a.height(), b.height());
      for (int y = 0; y < a.height(); ++y) {
        for (int x = 0; x < a.width(); ++x) {
          ASSERT_EQ(a.Mean(x, y).r, b.Mean(x, y).r)
              << width << " frame " << frame << " pixel " << x << ", " << y;
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * (160 + 150) * 120);
}

TEST(Renderer, SidecarCarriesPoseIntrinsicsAndTagPixels) {
  const scenes::Scenario s = Bundled();
  const ScenarioRenderer r(s, 2);
  // Frame 100: t = 25 s, the UAV at north -14 m.
  const RenderedFrame frame = r.Render(100);
  const nlohmann::json j = r.Sidecar(frame, {{"image", "frame_000100.png"}});
  EXPECT_EQ(j["frame"], 100);
  EXPECT_DOUBLE_EQ(j["time_s"].get<double>(), 25.0);
  EXPECT_EQ(j["files"]["image"], "frame_000100.png");
  EXPECT_NEAR(j["pose"]["p_in_nav_m"][0].get<double>(), -100 + 3.44 * 25, 1e-9);
  EXPECT_NEAR(j["pose"]["p_in_nav_m"][2].get<double>(), -45.0, 1e-9);
  EXPECT_EQ(j["intrinsics"]["width_px"], 160);
  EXPECT_DOUBLE_EQ(j["intrinsics"]["distortion"]["k1"].get<double>(), -0.05);
  ASSERT_EQ(j["tags"].size(), 4u);
  EXPECT_EQ(j["tags"][0]["role"], "goi");
  EXPECT_EQ(j["tags"][1]["role"], "target");
  EXPECT_EQ(j["tags"][3]["family"], "tag25h9");
  for (const auto& tag : j["tags"]) {
    const TagProjection p =
        ProjectTag(r.camera_model(), frame.pose, r.world().tags()[tag["index"].get<int>()]);
    EXPECT_EQ(tag["in_view"].get<bool>(), p.in_view);
    if (p.centre.in_front) {
      EXPECT_DOUBLE_EQ(tag["centre_px"][0].get<double>(), p.centre.px.x());
      EXPECT_DOUBLE_EQ(tag["centre_px"][1].get<double>(), p.centre.px.y());
    } else {
      EXPECT_TRUE(tag["centre_px"].is_null());
    }
    ASSERT_EQ(tag["corners_px"].size(), 4u);
  }
  // Some frame of the flight has the GOI tag in view, and then the mask shows it.
  bool seen = false;
  for (int k = 0; k < FrameCount(s) && !seen; k += 8) {
    const CameraPose pose = TruthCameraPose(s, FrameTime(s, k));
    const TagProjection p = ProjectTag(r.camera_model(), pose, r.world().tags()[0]);
    if (!p.in_view) continue;
    seen = true;
    const RenderedFrame f = r.Render(k);
    const int u = static_cast<int>(std::lround(p.centre.px.x()));
    const int v = static_cast<int>(std::lround(p.centre.px.y()));
    EXPECT_EQ(f.film.Tag(u, v), 0) << "frame " << k;
    EXPECT_NEAR(
        f.film.Depth(u, v),
        (pose.R_nav_from_camera.transpose() * (r.world().tags()[0].centre_in_nav - pose.p_in_nav))
            .z(),
        0.3);  // the central sample is up to 0.5 px from the projected centre
  }
  EXPECT_TRUE(seen);
}

TEST(Renderer, WritesDepthAndMaskFiles) {
  const ScenarioRenderer r(Bundled(), 2);
  const RenderedFrame frame = r.Render(50);
  const std::string dir = TempDir("files");
  frame.film.WriteDepthExr(dir + "/depth.exr");
  frame.film.WriteTagMask(dir + "/mask.png");
  WritePng(dir + "/frame.png", frame.image);
  const ImageU8 back = ReadImageU8(dir + "/frame.png");
  EXPECT_EQ(back.pixels, frame.image.pixels);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/depth.exr") > 0);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/mask.png") > 0);
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    EXPECT_THAT(entry.path().filename().string(), ::testing::Not(HasSubstr(".tmp.")));
  }
  std::filesystem::remove_all(dir);
}

TEST(Renderer, MotionBlurSpreadsTheSamplesAlongTheTrack) {
  const scenes::Scenario s = Bundled({"render.motion_blur=true", "render.exposure_time_s=0.1"});
  const std::vector<CameraPose> poses = SamplePoses(s, 70);  // the crate ahead
  ASSERT_EQ(poses.size(), 4u);
  double lo = 1e9, hi = -1e9;
  for (const CameraPose& p : poses) {
    lo = std::min(lo, p.p_in_nav.x());
    hi = std::max(hi, p.p_in_nav.x());
  }
  // Four time slots over 0.1 s at 3.44 m/s: centres span 3/4 of 0.344 m.
  EXPECT_NEAR(hi - lo, 0.75 * 0.344, 1e-9);
  const ScenarioRenderer blurred(s, 2);
  const ScenarioRenderer sharp(Bundled(), 2);
  EXPECT_NE(blurred.Render(100).image.pixels, sharp.Render(100).image.pixels);
}

// The sub-pixel samples are interpolated from the undistorted pixel centres:
// they must match the model's own undistortion of each sample position to
// the table's float resolution (one ulp, or 1e-9 near zero), under strong
// distortion too.
TEST(Camera, InterpolatedSamplesMatchTheModelsUndistortion) {
  scenes::CameraIntrinsics k = scenes::CameraIntrinsics::FromFieldOfView(96, 72, 60.0, true);
  k.distortion = {-0.3, 0.08, 0.002, -0.001, 0.0};
  const scenes::CameraModel model(k);
  for (int spp : {4, 9}) {
    const TabulatedCamera camera(model, spp, PixelWindow{10, 6, 70, 50});
    std::vector<Eigen::Vector2d> pixels;
    for (int y = 0; y < 50; ++y) {
      for (int x = 0; x < 70; ++x) {
        for (int s = 0; s < spp; ++s) {
          pixels.push_back(Eigen::Vector2d(10 + x, 6 + y) + camera.SampleOffset(s));
        }
      }
    }
    const std::vector<Eigen::Vector2d> direct = model.NormalizedFromPixels(pixels);
    const auto ulp = [](float v) { return std::abs(std::nextafter(v, INFINITY) - v); };
    double worst_px = 0.0;
    size_t i = 0;
    for (int y = 0; y < 50; ++y) {
      for (int x = 0; x < 70; ++x) {
        for (int s = 0; s < spp; ++s, ++i) {
          const CameraRay& r = camera.Ray(x, y, s);
          const float dx = static_cast<float>(direct[i].x());
          const float dy = static_cast<float>(direct[i].y());
          ASSERT_LE(std::abs(r.x - dx), ulp(dx) + 1e-9f)
              << "spp " << spp << " pixel " << x << "," << y;
          ASSERT_LE(std::abs(r.y - dy), ulp(dy) + 1e-9f)
              << "spp " << spp << " pixel " << x << "," << y;
          const Eigen::Vector2d back = model.PixelFromNormalized(Eigen::Vector2d(r.x, r.y));
          worst_px = std::max(worst_px, (back - pixels[i]).norm());
        }
      }
    }
    // What the float table itself resolves (a float ray of x ~ 0.6 at f ~ 83 px).
    EXPECT_LT(worst_px, 2e-5) << "spp " << spp;
  }
}

// The pixel centres come from a grid of undistorted nodes (camera.cpp
// UndistortedCentres): at the bundled lens and a large image the grid is
// coarse, under a strong lens on a small image it is fine, and either way
// every centre is within the stated 1e-5 px (plus the float table's own
// resolution) of the model's undistortion.
TEST(Camera, CentresFromTheUndistortedGridMatchTheModel) {
  struct Case {
    const char* name;
    int width, height;
    double fov_deg;
    scenes::Distortion distortion;
  };
  for (const Case& c :
       {Case{"bundled lens, 1280 x 960", 1280, 960, 30.0, {-0.05, 0.01, 0, 0, 0}},
        Case{"strong lens, 640 x 480", 640, 480, 60.0, {-0.3, 0.08, 0.002, -0.001, 0.0}}}) {
    SCOPED_TRACE(c.name);
    scenes::CameraIntrinsics k =
        scenes::CameraIntrinsics::FromFieldOfView(c.width, c.height, c.fov_deg, true);
    k.distortion = c.distortion;
    const scenes::CameraModel model(k);
    const TabulatedCamera camera(model, 1);
    std::vector<Eigen::Vector2i> at;
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) {
        const bool border = x < 3 || y < 3 || x >= c.width - 3 || y >= c.height - 3;
        if (border || (x % 7 == 0 && y % 5 == 0)) at.emplace_back(x, y);
      }
    }
    std::vector<Eigen::Vector2d> pixels;
    for (const Eigen::Vector2i& p : at) pixels.emplace_back(p.x(), p.y());
    const std::vector<Eigen::Vector2d> direct = model.NormalizedFromPixels(pixels);
    double worst_px = 0.0;
    for (size_t i = 0; i < at.size(); ++i) {
      const CameraRay& r = camera.Ray(at[i].x(), at[i].y(), 0);
      const double ulp = std::max(std::abs(std::nextafter(r.x, INFINITY) - r.x),
                                  std::abs(std::nextafter(r.y, INFINITY) - r.y));
      const double err = std::max(std::abs(r.x - direct[i].x()), std::abs(r.y - direct[i].y()));
      worst_px = std::max(worst_px, (err - ulp) * k.fx_px);
    }
    EXPECT_LT(worst_px, 1e-5) << "grid step " << camera.grid_step_px() << " px";
    if (c.width == 1280) {
      EXPECT_GE(camera.grid_step_px(), 8);  // what makes set-up cheap
    } else {
      EXPECT_LT(camera.grid_step_px(), 16);  // the check refined the grid
    }
    std::cout << c.name << ": grid step " << camera.grid_step_px() << " px, worst " << worst_px
              << " px beyond the float table\n";
  }
}

// Shadow rays go only to what can cast a shadow, and only where the ray
// towards the sun meets its bounds: the image must equal the one traced
// against the whole scene (a shadow offset under kTagLiftM turns the culling
// off), the crate's shadow included.
TEST(Integrator, CulledShadowRaysGiveTheSameImage) {
  const scenes::Scenario s =
      Bundled({"render.spp=1", "camera.width_px=320", "camera.height_px=240"});
  const ScenarioRenderer r(s, 2);
  ASSERT_NE(r.world().shadow_scene(), nullptr);  // the crate
  SunSkyOptions culled = SunSkyOptionsFor(s.render);
  SunSkyOptions full = culled;
  full.shadow_offset_m = 0.5 * kTagLiftM;
  SunSkyOptions none = culled;
  none.shadows = false;
  const std::vector<CameraPose> poses = SamplePoses(s, 70);  // the crate ahead
  const auto film = [&](const SunSkyOptions& o) {
    const SunSkyIntegrator integrator(o);
    return Renderer(r.world(), r.camera(), integrator, RenderOptions{2}).Render(poses);
  };
  const Film a = film(culled), b = film(full), c = film(none);
  int differ = 0, shadowed = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      differ += std::abs(a.Mean(x, y).r - b.Mean(x, y).r) > 1e-4f;
      shadowed += a.Mean(x, y).r < c.Mean(x, y).r - 1e-3f;
    }
  }
  EXPECT_GT(shadowed, 20);                           // the crate's shadow is there
  EXPECT_LE(differ, a.width() * a.height() / 1000);  // shadow-edge pixels at most
  scenes::Scenario flat = s;
  flat.world.models.clear();
  EXPECT_EQ(ScenarioRenderer(flat, 1).world().shadow_scene(), nullptr);
}

TEST(Texture, FootprintFilteringAveragesAtRange) {
  // A 64 x 64 checkerboard of 1-texel squares: a footprint of many texels sees the mean.
  std::vector<Rgb> texels(64 * 64);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) texels[y * 64 + x] = Rgb(((x + y) % 2) ? 1.0f : 0.0f);
  }
  const MipTexture t(64, 64, texels, TextureWrap::kRepeat);
  EXPECT_EQ(t.level_count(), 7);
  for (float u : {0.1f, 0.37f, 0.8f}) {
    EXPECT_NEAR(t.Sample(u, 0.3f, 8.0f / 64, 0.0f, 0.0f, 8.0f / 64).r, 0.5f, 1e-3);
    // Anisotropic: long along u, 1.5 texels along v (this Nyquist-rate checker is the
    // worst case for the -0.5 level-of-detail bias).
    EXPECT_NEAR(t.Sample(u, 0.3f, 16.0f / 64, 0.0f, 0.0f, 1.5f / 64).r, 0.5f, 0.1);
  }
  // A tiny footprint sees the texel itself.
  EXPECT_NEAR(t.Sample((3 + 0.5f) / 64, (4 + 0.5f) / 64, 1e-4f, 0, 0, 1e-4f).r, 1.0f, 1e-4);
}

// The packet filter is the scalar filter, lane by lane, and its AVX2 and
// portable kernels agree to the bit: random footprints
// (isotropic to beyond the anisotropy cap, some degenerate), coordinates far
// outside [0, 1], both wrap modes and a non-power-of-two texture.
TEST(Texture, SampleGreyMatchesSampleLaneByLane) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (const auto& [w, h] : {std::pair{64, 32}, std::pair{48, 40}}) {
    std::vector<float> grey(static_cast<size_t>(w) * h);
    for (float& g : grey) g = unit(rng);
    for (TextureWrap wrap : {TextureWrap::kRepeat, TextureWrap::kClamp}) {
      const MipTexture t(w, h, grey, wrap);
      int compared = 0;
      for (int packet = 0; packet < 200; ++packet) {
        TextureLanes lanes;
        for (int l = 0; l < kTextureLanes; ++l) {
          lanes.u[l] = 6.0f * unit(rng) - 3.0f;
          lanes.v[l] = 6.0f * unit(rng) - 3.0f;
          const float scale = std::pow(10.0f, 4.0f * unit(rng) - 3.5f);  // 3e-4 .. 3 of the side
          const float angle = 6.2831853f * unit(rng);
          const float stretch = std::pow(2.0f, 5.0f * unit(rng));  // up to 32: past the cap of 8
          lanes.dudx[l] = scale * std::cos(angle);
          lanes.dvdx[l] = scale * std::sin(angle);
          lanes.dudy[l] = -scale / stretch * std::sin(angle);
          lanes.dvdy[l] = scale / stretch * std::cos(angle);
          if (l == 3) lanes.dudx[l] = lanes.dvdx[l] = lanes.dudy[l] = lanes.dvdy[l] = 0.0f;
          if (l == 5) lanes.dudx[l] = INFINITY;
        }
        float out[kTextureLanes], portable[kTextureLanes];
        t.SampleGrey(lanes, out);
        t.SampleGrey(lanes, portable, TextureKernel::kPortable);
        for (int l = 0; l < kTextureLanes; ++l) {
          // The CPU's kernel (AVX2 where it has it) gives the portable bits.
          ASSERT_EQ(out[l], portable[l]) << "lane " << l;
          const float expected = t.Sample(lanes.u[l], lanes.v[l], lanes.dudx[l], lanes.dvdx[l],
                                          lanes.dudy[l], lanes.dvdy[l])
                                     .r;
          ASSERT_NEAR(out[l], expected, 2e-5f)
              << w << "x" << h << " wrap " << static_cast<int>(wrap) << " lane " << l << " u "
              << lanes.u[l] << " v " << lanes.v[l];
          ++compared;
        }
      }
      EXPECT_EQ(compared, 200 * kTextureLanes);
    }
  }
  const MipTexture rgb(2, 2, std::vector<Rgb>(4, Rgb(0.5f)), TextureWrap::kRepeat);
  float out[kTextureLanes];
  EXPECT_THROW(rgb.SampleGrey(TextureLanes{}, out), std::logic_error);
}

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

TEST(World, GltfModelsAreConvertedFromYUpAndPlaced) {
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
  const World world(device, s);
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

TEST(World, BundledCrateLoadsWithItsTexture) {
  const ScenarioRenderer r(Bundled(), 1);
  const auto& m = r.scenario().world.models[0];
  // The crate's top (1.2 m) seen from straight above its centre.
  const RayHit hit =
      r.world().Intersect(m.p_in_nav + Eigen::Vector3d(0, 0, -20), Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 20.0 - 1.2, 1e-4);
  EXPECT_TRUE(r.world().surface(hit.geom_id).texture != nullptr);
}

TEST(World, BadInputNamesTheFileAndTheField) {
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

TEST(Renderer, DetectsTheBundledScenariosTagsWhereTheSidecarSaysTheyAre) {
  const scenes::Scenario s = Bundled({"camera.width_px=640", "camera.height_px=480"});
  const ScenarioRenderer r(s, 2);
  harness::AprilTagDetectorOptions o;
  o.families = {"tag36h11", "tag25h9"};
  harness::AprilTagDetector detector(o);
  int matched = 0;
  for (int k : {10, 60, 110}) {
    const RenderedFrame f = r.Render(k);
    const auto found = detector.Detect(f.image.pixels.data(), f.image.width, f.image.height);
    for (const auto& d : found) {
      for (const TagInstance& t : r.world().tags()) {
        if (t.spec.id != d.id || t.spec.family != d.family) continue;
        const TagProjection p = ProjectTag(r.camera_model(), f.pose, t);
        ASSERT_TRUE(p.in_view) << "frame " << k << " tag " << t.index;
        EXPECT_LT((d.centre_px - p.centre.px).norm(), 0.3) << "frame " << k << " tag " << t.index;
        ++matched;
      }
    }
  }
  EXPECT_GE(matched, 2);
}

}  // namespace
}  // namespace geoloc::renderer
