// Heightmap terrain end to end (issue 16's acceptance): a 16-bit PNG
// written with GDAL from an analytic surface, rendered by both backends
// looking straight down at each tag; the point every pixel's depth
// recovers lies on the terrain function (scenes/terrain.h) and, under each
// tag, at the tag's stated height, to 1 cm.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/renderer/osmesa_frame_renderer.h"
#include "geoloc_test/heightmap_files.h"
#include "renderer_test_support.h"

namespace geoloc::renderer {
namespace {

constexpr int kSide = 61;          // samples a side
constexpr double kResM = 0.5;      // between samples
constexpr double kScaleM = 0.001;  // per count
constexpr double kCountZeroDownM = 10.0;

double UpM(double n, double e) {
  return 0.08 * n + 0.05 * e + 1.5 * std::exp(-((n - 4) * (n - 4) + (e + 3) * (e + 3)) / 20.0);
}
// The file: a 16-bit PNG of counts (1 mm each, count 0 at down 10 m), or
// a float GeoTIFF of heights in metres with its 0.5 m pixel in UTM 48N.
enum class Format { kPng16, kGeoTiff };
double Value(Format f, double n, double e) {
  if (f == Format::kGeoTiff) return static_cast<float>(UpM(n, e));
  return static_cast<double>(std::lround((UpM(n, e) + kCountZeroDownM) / kScaleM));
}
// The stated down of a tag at a sample (the sample's own height).
double DownAtSample(Format f, double n, double e) {
  if (f == Format::kGeoTiff) return -Value(f, n, e);
  return kCountZeroDownM - kScaleM * Value(f, n, e);
}

std::string Fixed(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

scenes::Scenario TerrainScenario(const std::string& dir, Format format = Format::kPng16) {
  geoloc::test::HeightImage im;
  im.rows = kSide;
  im.cols = kSide;
  for (int r = 0; r < kSide; ++r) {
    for (int c = 0; c < kSide; ++c) {
      const double n = (0.5 * (kSide - 1) - r) * kResM, e = (c - 0.5 * (kSide - 1)) * kResM;
      im.values.push_back(Value(format, n, e));
    }
  }
  const bool tif = format == Format::kGeoTiff;
  if (tif) {
    im.type = GDT_Float32;
    im.pixel_m = kResM;
    im.epsg = 32648;
  }
  geoloc::test::WriteHeightImage(dir + (tif ? "/terrain.tif" : "/terrain.png"), im,
                                 tif ? "GTiff" : "PNG");
  const double goi_d = DownAtSample(format, -6, 0), target_d = DownAtSample(format, 6, 4.5);
  std::ofstream(dir + "/terrain.yaml")
      << "maneuver: overflight\n"
         "camera: {mount: forward, width_px: 64, height_px: 64, fov_deg: 40}\n"
         "flight: {path: line, altitude_m: 30, line: {start_north_m: -20, length_m: 40}}\n"
         "goi: {north_m: -6, east_m: 0, down_m: "
      << Fixed(goi_d) << "}\ntarget: {north_m: 6, east_m: 4.5, down_m: " << Fixed(target_d)
      << ", shot_time_s: 5}\n"
         "world:\n"
      << (tif ? "  ground: {kind: heightmap, file: terrain.tif}\n"
              : "  ground: {kind: heightmap, file: terrain.png, resolution_m: 0.5, "
                "height_scale_m: 0.001, down_m: 10}\n")
      << "  tags:\n"
         "    - {id: 0, size_m: 1.0, north_m: -6, east_m: 0, down_m: "
      << Fixed(goi_d)
      << ", role: goi}\n    - {id: 1, size_m: 1.0, north_m: 6, east_m: 4.5, down_m: "
      << Fixed(target_d) << ", yaw_deg: 30, role: target}\n"
      << "    - {id: 2, size_m: 0.8, north_m: 3.5, east_m: -3, down_m: "
      << Fixed(DownAtSample(format, 3.5, -3)) << "}\n"
      << "render: {spp: 1, region: full, shadows: true}\n";
  return scenes::LoadScenario(dir + "/terrain.yaml");
}

struct Errors {
  double terrain_max_m = 0.0;  // |recovered - Terrain::DownAt| off the tags
  double pad_max_m = 0.0;      // |recovered - stated down| on the pad around a tag
  double tag_max_m = 0.0;      // |recovered - (stated down - lift)| on the tag print
  int terrain_px = 0, pad_px = 0, tag_px = 0;
};

// Looks straight down from 12 m above each tag and compares every pixel.
Errors Measure(const FrameRenderer& r) {
  Errors out;
  const SceneMesh& mesh = r.mesh();
  const TabulatedCamera camera(r.camera_model(), 1);
  for (const TagInstance& tag : mesh.tags) {
    geometry::Rigid3d pose;  // camera x east, y south, z down
    pose.rotation.col(0) = Eigen::Vector3d(0, 1, 0);
    pose.rotation.col(1) = Eigen::Vector3d(-1, 0, 0);
    pose.rotation.col(2) = Eigen::Vector3d(0, 0, 1);
    pose.translation = tag.spec.p_in_nav - Eigen::Vector3d(0, 0, 12.0);
    const RenderedFrame f = r.RenderAt(pose, 0);
    const Film& film = f.films.at(0);
    const double half_pad = scenes::TagPadHalfWidthM(tag.spec);
    for (int y = 0; y < film.height(); ++y) {
      for (int x = 0; x < film.width(); ++x) {
        const double depth = film.Depth(x, y);
        if (!std::isfinite(depth)) continue;
        const CameraRay& ray = camera.Ray(x, y, camera.central_sample());
        const Eigen::Vector3d p = pose * (depth * Eigen::Vector3d(ray.x, ray.y, 1.0));
        const int on = film.Tag(x, y);
        if (on >= 0) {
          out.tag_max_m = std::max(out.tag_max_m,
                                   std::abs(p.z() - (mesh.tags[on].spec.p_in_nav.z() - kTagLiftM)));
          ++out.tag_px;
          continue;
        }
        out.terrain_max_m =
            std::max(out.terrain_max_m, std::abs(p.z() - mesh.terrain.DownAt(p.x(), p.y())));
        ++out.terrain_px;
        const Eigen::Vector3d d = p - tag.spec.p_in_nav;
        if (std::abs(d.x()) < half_pad && std::abs(d.y()) < half_pad) {
          out.pad_max_m = std::max(out.pad_max_m, std::abs(p.z() - tag.spec.p_in_nav.z()));
          ++out.pad_px;
        }
      }
    }
  }
  return out;
}

void ExpectOnTerrain(const Errors& e, const char* backend) {
  SCOPED_TRACE(backend);
  EXPECT_GT(e.tag_px, 100);
  EXPECT_GT(e.pad_px, 100);
  EXPECT_GT(e.terrain_px, 3000);
  EXPECT_LE(e.tag_max_m, 0.01);
  EXPECT_LE(e.pad_max_m, 0.01);
  EXPECT_LE(e.terrain_max_m, 0.01);
  std::printf("%s: max |error| tag %.2e m (%d px), pad %.2e m (%d px), terrain %.2e m (%d px)\n",
              backend, e.tag_max_m, e.tag_px, e.pad_max_m, e.pad_px, e.terrain_max_m, e.terrain_px);
}

TEST(TerrainRender, HeightmapUnderEachTagMatchesItsStatedHeightEmbree) {
  const scenes::Scenario s = TerrainScenario(test::TempDir("terrain_embree"));
  const EmbreeFrameRenderer r(s, 2);
  // The terrain function is the analytic surface at every sample.
  const scenes::Terrain& t = r.mesh().terrain;
  EXPECT_DOUBLE_EQ(t.DownAt(-12.5, 9.0), DownAtSample(Format::kPng16, -12.5, 9.0));
  EXPECT_NEAR(t.DownAt(-12.5, 9.0), -UpM(-12.5, 9.0), 0.5 * kScaleM + 1e-12);
  ExpectOnTerrain(Measure(r), "embree");
}

TEST(TerrainRender, GeoTiffUnderEachTagMatchesItsStatedHeightEmbree) {
  const scenes::Scenario s = TerrainScenario(test::TempDir("terrain_geotiff"), Format::kGeoTiff);
  const EmbreeFrameRenderer r(s, 2);
  // Its pixel size came from the geotransform; the heights are the floats written.
  EXPECT_DOUBLE_EQ(r.mesh().terrain.grid().resolution_m, kResM);
  EXPECT_DOUBLE_EQ(r.mesh().terrain.DownAt(-12.5, 9.0), -Value(Format::kGeoTiff, -12.5, 9.0));
  ExpectOnTerrain(Measure(r), "embree, GeoTIFF");
}

TEST(TerrainRender, HeightmapUnderEachTagMatchesItsStatedHeightOsmesa) {
  const scenes::Scenario s = TerrainScenario(test::TempDir("terrain_osmesa"));
  const OsmesaFrameRenderer r(s, 2);
  ExpectOnTerrain(Measure(r), "osmesa");
}

TEST(TerrainRender, ATagOffTheHeightmapIsRefusedWithTheTerrainsHeight) {
  const std::string dir = test::TempDir("terrain_off");
  scenes::Scenario s = TerrainScenario(dir);
  s.world.tags[2].p_in_nav.z() -= 0.05;
  EXPECT_NE(test::WorldErrorOf(s).find("world.tags[2].down_m is"), std::string::npos)
      << test::WorldErrorOf(s);
  EXPECT_NE(test::WorldErrorOf(s).find("set down_m: " +
                                       Fixed(DownAtSample(Format::kPng16, 3.5, -3)).substr(0, 5)),
            std::string::npos)
      << test::WorldErrorOf(s);
}

// A tilted plane of uniform albedo under the SunSky model (the derivation of
// radiometry_test.cpp with the plane's normal): every pixel's film radiance
// is L = rho (E_sun max(0, n . s) + E_sky), n = (gn, ge, -1) / |.| the upward
// normal of down = gn north + ge east, s the direction to the sun.
TEST(TerrainRender, TiltedPlaneIsTheSunSkyModelsRadianceOnBothBackends) {
  constexpr double kRho = 0.6, kSun = 0.8, kSky = 0.35, kEl = 40.0, kAz = 135.0;
  for (const char* backend : {"embree", "osmesa"}) {
    for (const double aspect : {135.0, 315.0, 20.0}) {
      const double slope = 20.0 * M_PI / 180.0, a = aspect * M_PI / 180.0;
      const double gn = std::tan(slope) * std::cos(a), ge = std::tan(slope) * std::sin(a);
      const Eigen::Vector3d n = Eigen::Vector3d(gn, ge, -1.0).normalized();
      const double el = kEl * M_PI / 180.0, az = kAz * M_PI / 180.0;
      const Eigen::Vector3d sun(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                -std::sin(el));
      const double radiance = kRho * (kSun * std::max(0.0, n.dot(sun)) + kSky);
      char yaml[1400];
      std::snprintf(
          yaml, sizeof yaml,
          "maneuver: overflight\nrenderer: %s\n"
          "camera: {mount: forward, depression_deg: 60, width_px: 48, height_px: 36, "
          "fov_deg: 30}\n"
          "flight: {path: line, altitude_m: 45, line: {start_north_m: -100, length_m: 115}}\n"
          "goi: {}\ntarget: {north_m: 58, east_m: 5, shot_time_s: 31.98}\n"
          "world: {ground: {kind: tilted_plane, slope_deg: 20, aspect_deg: %.17g, albedo: %.17g}}\n"
          "render: {spp: 1, sun_azimuth_deg: %.17g, sun_elevation_deg: %.17g, "
          "sun_irradiance: %.17g, sky_ambient: %.17g, shadows: true, output: grey}\n",
          backend, aspect, kRho, kAz, kEl, kSun, kSky);
      const scenes::Scenario s = scenes::LoadScenarioFromString(yaml, "tilted");
      const std::unique_ptr<FrameRenderer> r = MakeFrameRenderer(s, 2);
      double worst = 0.0;
      int pixels = 0;
      for (const int frame : {0, 60}) {
        const RenderedFrame f = r->Render(frame);
        const Film& film = f.films.at(0);
        for (int y = 0; y < film.height(); ++y) {
          for (int x = 0; x < film.width(); ++x) {
            worst = std::max(worst, std::abs(film.Mean(x, y).r - radiance) / radiance);
            ++pixels;
          }
        }
      }
      std::printf("%s aspect %g: L %.5f (n.s %.4f), max relative error %.1e over %d px\n", backend,
                  aspect, radiance, n.dot(sun), worst, pixels);
      EXPECT_LE(worst, 1e-5) << backend << " aspect " << aspect;
    }
  }
}

}  // namespace
}  // namespace geoloc::renderer
