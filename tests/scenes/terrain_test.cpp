// The terrain function (scenes/terrain.h) against analytic truth, the
// heightmap reader (GDAL) on files written by GDAL's own writers, and the
// errors of bad terrain keys and files.
#include "geoloc/scenes/terrain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "geoloc/scenes/heightmap_reader.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc_test/heightmap_files.h"
#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

std::string Scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_terrain_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

GroundSpec Tilted(double down, double n0, double e0, double slope_deg, double aspect_deg) {
  GroundSpec g;
  g.kind = GroundKind::kTiltedPlane;
  g.down_m = down;
  g.north_m = n0;
  g.east_m = e0;
  g.slope_deg = slope_deg;
  g.aspect_deg = aspect_deg;
  return g;
}

TEST(Terrain, TiltedPlaneFallsTowardsItsAspect) {
  const Terrain t = Terrain::FromGround(Tilted(-2.0, 10.0, -5.0, 20.0, 30.0));
  EXPECT_DOUBLE_EQ(t.DownAt(10.0, -5.0), -2.0);
  // 10 m along the aspect (30 deg east of north): down grows by 10 tan 20 deg.
  const double a = 30.0 * kPi / 180.0;
  EXPECT_NEAR(t.DownAt(10.0 + 10 * std::cos(a), -5.0 + 10 * std::sin(a)),
              -2.0 + 10 * std::tan(20.0 * kPi / 180.0), 1e-12);
  // Across the aspect: level.
  EXPECT_NEAR(t.DownAt(10.0 - 7 * std::sin(a), -5.0 + 7 * std::cos(a)), -2.0, 1e-12);
}

// A grid of samples of f (heights up, counts = metres with scale 1).
HeightSamples Sampled(int rows, int cols, double res, double cn, double ce,
                      const std::function<double(double, double)>& up_m) {
  HeightSamples s;
  s.rows = rows;
  s.cols = cols;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double n = cn + (0.5 * (rows - 1) - r) * res;
      const double e = ce + (c - 0.5 * (cols - 1)) * res;
      s.values.push_back(up_m(n, e));
    }
  }
  return s;
}

GroundSpec Map(double res, double cn, double ce) {
  GroundSpec g;
  g.kind = GroundKind::kHeightmap;
  g.file = "x.png";
  g.resolution_m = res;
  g.north_m = cn;
  g.east_m = ce;
  return g;
}

TEST(Terrain, HeightmapOfAPlaneIsThatPlaneEverywhere) {
  const auto up = [](double n, double e) { return 3.0 + 0.21 * n - 0.37 * e; };
  const Terrain t = Terrain::FromGrid(
      PlaceHeightmap(Map(0.5, 4.0, -3.0), Sampled(21, 17, 0.5, 4.0, -3.0, up), "x.png"));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> n(4.0 - 5.0, 4.0 + 5.0), e(-3.0 - 4.0, -3.0 + 4.0);
  for (int i = 0; i < 2000; ++i) {
    const double pn = n(rng), pe = e(rng);
    ASSERT_NEAR(t.DownAt(pn, pe), -up(pn, pe), 1e-12) << pn << ", " << pe;
  }
  // Outside the map: no ground.
  EXPECT_TRUE(std::isnan(t.DownAt(4.0 + 5.01, -3.0)));
  EXPECT_TRUE(std::isnan(t.DownAt(4.0, -3.0 - 4.01)));
}

TEST(Terrain, HeightmapOfAQuadraticIsExactAtVerticesAndLinearOnTheDrawnTriangles) {
  const auto up = [](double n, double e) { return 0.05 * n * n - 0.03 * n * e + 0.02 * e * e; };
  const double res = 1.0;
  const HeightGrid g = PlaceHeightmap(Map(res, 0, 0), Sampled(11, 11, res, 0, 0, up), "x.png");
  const Terrain t = Terrain::FromGrid(g);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      ASSERT_DOUBLE_EQ(t.DownAt(g.NorthOf(r), g.EastOf(c)), -up(g.NorthOf(r), g.EastOf(c)));
    }
  }
  // Within a cell: the two triangles split on the north-west to south-east
  // diagonal, each the plane through its three vertices (what the mesh
  // draws), which a bilinear patch is not.
  const int r = 3, c = 6;
  const Eigen::Vector3d a(g.NorthOf(r), g.EastOf(c), g.Down(r, c));
  const Eigen::Vector3d b(g.NorthOf(r), g.EastOf(c + 1), g.Down(r, c + 1));
  const Eigen::Vector3d cc(g.NorthOf(r + 1), g.EastOf(c), g.Down(r + 1, c));
  const Eigen::Vector3d d(g.NorthOf(r + 1), g.EastOf(c + 1), g.Down(r + 1, c + 1));
  const auto on_plane = [](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                           const Eigen::Vector3d& p2, double n, double e) {
    const Eigen::Vector3d normal = (p1 - p0).cross(p2 - p0);
    return p0.z() - (normal.x() * (n - p0.x()) + normal.y() * (e - p0.y())) / normal.z();
  };
  // North-east of the diagonal (triangle a-b-d) and south-west (a-c-d).
  EXPECT_NEAR(t.DownAt(a.x() - 0.2, a.y() + 0.7), on_plane(a, b, d, a.x() - 0.2, a.y() + 0.7),
              1e-12);
  EXPECT_NEAR(t.DownAt(a.x() - 0.7, a.y() + 0.2), on_plane(a, cc, d, a.x() - 0.7, a.y() + 0.2),
              1e-12);
  const double bilinear = 0.25 * (a.z() + b.z() + cc.z() + d.z());
  EXPECT_GT(std::abs(t.DownAt(a.x() - 0.5, a.y() + 0.5) - bilinear), 1e-3)
      << "the cell centre lies on the diagonal, not at the bilinear mean";
  EXPECT_NEAR(t.DownAt(a.x() - 0.5, a.y() + 0.5), 0.5 * (a.z() + d.z()), 1e-12);
}

TEST(Terrain, PadsLevelTheGroundUnderEveryTag) {
  const auto up = [](double n, double e) { return 0.2 * n + 0.1 * e; };
  HeightGrid g = PlaceHeightmap(Map(0.5, 0, 0), Sampled(41, 41, 0.5, 0, 0, up), "x.png");
  TagSpec tag;
  tag.size_m = 1.0;
  tag.p_in_nav = Eigen::Vector3d(2.0, -3.0, -up(2.0, -3.0));
  PressTagPads({tag}, &g);
  const Terrain t = Terrain::FromGrid(g);
  const double half = TagPadHalfWidthM(tag);
  for (double dn = -half; dn <= half; dn += 0.05) {
    for (double de = -half; de <= half; de += 0.05) {
      ASSERT_DOUBLE_EQ(t.DownAt(2.0 + dn, -3.0 + de), tag.p_in_nav.z()) << dn << ", " << de;
    }
  }
  // Beyond the pad's cells the map is untouched.
  EXPECT_DOUBLE_EQ(t.DownAt(2.0 + half + 1.0, -3.0), -up(2.0 + half + 1.0, -3.0));
}

TEST(Terrain, TagsMustSitOnTheTerrain) {
  const auto up = [](double n, double e) { return 0.2 * n + 0.1 * e; };
  const Terrain map =
      Terrain::FromGrid(PlaceHeightmap(Map(0.5, 0, 0), Sampled(41, 41, 0.5, 0, 0, up), "x.png"));
  TagSpec tag;
  tag.size_m = 1.0;
  tag.p_in_nav = Eigen::Vector3d(2.0, -3.0, -up(2.0, -3.0) + 0.005);
  EXPECT_EQ(CheckTagsOnTerrain({tag}, map), "");
  tag.p_in_nav.z() += 0.01;  // 1.5 cm off
  EXPECT_THAT(CheckTagsOnTerrain({tag}, map),
              AllOf(HasSubstr("world.tags[0].down_m is -0.085"), HasSubstr("lies at down -0.1"),
                    HasSubstr("set down_m: -0.1")));
  tag.p_in_nav = Eigen::Vector3d(9.0, 0.0, -up(9.0, 0.0));  // the pad leaves the 20 m map
  EXPECT_THAT(CheckTagsOnTerrain({tag}, map), HasSubstr("leaves the heightmap's grid"));
  // A tilted plane buries a flat tag; the message says by how much.
  const Terrain slope = Terrain::FromGround(Tilted(0, 0, 0, 5.0, 90.0));
  tag.p_in_nav = Eigen::Vector3d(0, 0, 0);
  EXPECT_THAT(CheckTagsOnTerrain({tag}, slope),
              AllOf(HasSubstr("rises up to 0.13"), HasSubstr("use kind: heightmap")));
  EXPECT_EQ(CheckTagsOnTerrain({tag}, Terrain::FromGround(Tilted(0, 0, 0, 0.01, 90.0))), "");
  // The plane keeps its rule: a tag may float above it.
  tag.p_in_nav.z() = -5.0;
  EXPECT_EQ(CheckTagsOnTerrain({tag}, Terrain::FromGround(GroundSpec{})), "");
}

TEST(Terrain, LoaderReadsTheTerrainKindsAndRefusesAnotherKindsKeys) {
  const Scenario s = LoadScenarioFromString(
      std::string(test::kMinimal) +
          "world:\n  ground: {kind: tilted_plane, down_m: 1, north_m: 2, east_m: 3, "
          "slope_deg: 4, aspect_deg: 5}\n",
      "x.yaml");
  EXPECT_EQ(s.world.ground.kind, GroundKind::kTiltedPlane);
  EXPECT_DOUBLE_EQ(s.world.ground.slope_deg, 4.0);
  EXPECT_DOUBLE_EQ(s.world.ground.aspect_deg, 5.0);
  const Scenario h = LoadScenarioFromString(
      std::string(test::kMinimal) +
          "world:\n  ground: {kind: heightmap, file: a.png, resolution_m: 0.5, "
          "height_scale_m: 0.001, north_m: 1}\n",
      "x.yaml");
  EXPECT_EQ(h.world.ground.file, "a.png");
  EXPECT_DOUBLE_EQ(h.world.ground.height_scale_m, 0.001);
  EXPECT_THAT(test::ErrorOf(std::string(test::kMinimal) +
                            "world:\n  ground: {kind: heightmap, file: a.png, slope_deg: 3}\n"),
              HasSubstr("world.ground.slope_deg is not used with kind: heightmap"));
  EXPECT_THAT(test::ErrorOf(std::string(test::kMinimal) + "world:\n  ground: {kind: heightmap}\n"),
              HasSubstr("file"));
  EXPECT_THAT(test::ErrorOf(std::string(test::kMinimal) +
                            "world:\n  ground: {kind: tilted_plane, slope_deg: 75}\n"),
              HasSubstr("world.ground.slope_deg must be in [0, 60]"));
  EXPECT_THAT(test::ErrorOf(std::string(test::kMinimal) +
                            "world:\n  ground: {kind: heightmap, file: a.png, "
                            "resolution_m: -1}\n"),
              HasSubstr("world.ground.resolution_m must be in (0, 1000]"));
  // A tag off a tilted plane is refused at load, with the plane's height there.
  EXPECT_THAT(test::ErrorOf(std::string(test::kMinimal) +
                            "world:\n  ground: {kind: tilted_plane, slope_deg: 0.001}\n"
                            "  tags:\n    - {id: 0, size_m: 1, down_m: 0.5}\n"),
              HasSubstr("world.tags[0].down_m is 0.5 m but the terrain under its centre"));
}

std::string ReadError(const std::string& path) {
  try {
    ReadHeightSamples(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HeightmapReader, Reads16BitPngAndGeoTiff) {
  test::HeightImage im;
  im.rows = 3;
  im.cols = 4;
  im.values = {0, 1, 2, 65535, 10, 11, 12, 13, 20, 21, 22, 23};
  const std::string png = Scratch("h16.png");
  test::WriteHeightImage(png, im, "PNG");
  const HeightSamples p = ReadHeightSamples(png);
  EXPECT_EQ(p.rows, 3);
  EXPECT_EQ(p.cols, 4);
  EXPECT_EQ(p.resolution_m, 0.0);
  EXPECT_EQ(p.values, im.values);
  // A float GeoTIFF in UTM 48N (metres): its pixel size is the resolution.
  im.type = GDT_Float32;
  im.values = {0.5, 1.25, 2, -3, 10, 11, 12, 13, 20, 21, 22, 23.75};
  im.pixel_m = 2.0;
  im.epsg = 32648;
  const std::string tif = Scratch("dem.tif");
  test::WriteHeightImage(tif, im, "GTiff");
  const HeightSamples t = ReadHeightSamples(tif);
  EXPECT_DOUBLE_EQ(t.resolution_m, 2.0);
  EXPECT_EQ(t.values, im.values);
  GroundSpec g = Map(0.0, 0, 0);
  const HeightGrid grid = PlaceHeightmap(g, t, tif);
  EXPECT_DOUBLE_EQ(grid.resolution_m, 2.0);
  EXPECT_DOUBLE_EQ(grid.Down(0, 3), 3.0);  // up -3 m
  g.resolution_m = 1.0;
  try {
    PlaceHeightmap(g, t, tif);
    ADD_FAILURE() << "a resolution_m other than the GeoTIFF's was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("world.ground.resolution_m"),
                                HasSubstr("differs from the GeoTIFF's own pixel size, 2 m")));
  }
}

TEST(HeightmapReader, BadFilesAreRefusedNamingTheFileAndTheFix) {
  EXPECT_THAT(ReadError(Scratch("missing.png")), HasSubstr("missing.png"));
  test::HeightImage im;
  im.rows = 2;
  im.cols = 2;
  im.values = {1, 2, 3, 4};
  im.type = GDT_Byte;
  const std::string byte = Scratch("h8.png");
  test::WriteHeightImage(byte, im, "PNG");
  EXPECT_THAT(ReadError(byte), AllOf(HasSubstr("h8.png: world.ground.file"), HasSubstr("Byte"),
                                     HasSubstr("save it as a 16-bit")));
  im.type = GDT_UInt16;
  im.cols = kMaxHeightmapSide + 1;
  im.values.assign(static_cast<size_t>(im.rows) * im.cols, 0.0);
  const std::string wide = Scratch("wide.tif");
  test::WriteHeightImage(wide, im, "GTiff");
  EXPECT_THAT(ReadError(wide),
              AllOf(HasSubstr("wide.tif"), HasSubstr("8193 x 2"), HasSubstr("resample it")));
  im.cols = 2;
  im.type = GDT_Float32;
  im.values = {1, std::numeric_limits<double>::quiet_NaN(), 3, 4};
  const std::string nan = Scratch("nan.tif");
  test::WriteHeightImage(nan, im, "GTiff");
  const HeightSamples s = ReadHeightSamples(nan);  // NaN is a value; placing it fails
  try {
    PlaceHeightmap(Map(1.0, 0, 0), s, nan);
    ADD_FAILURE() << "a NaN height was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("nan.tif: world.ground.file"),
                                HasSubstr("row 0, column 1"), HasSubstr("not a finite height")));
  }
  im.values = {1, -9999, 3, 4};
  im.has_nodata = true;
  im.nodata = -9999;
  const std::string hole = Scratch("hole.tif");
  test::WriteHeightImage(hole, im, "GTiff");
  EXPECT_THAT(ReadError(hole),
              AllOf(HasSubstr("hole.tif"), HasSubstr("no-data"), HasSubstr("gdal_fillnodata")));
  im.has_nodata = false;
  im.pixel_m = 0.0001;
  im.epsg = 4326;  // degrees
  const std::string geo = Scratch("geographic.tif");
  test::WriteHeightImage(geo, im, "GTiff");
  EXPECT_THAT(ReadError(geo), AllOf(HasSubstr("geographic.tif"), HasSubstr("not projected")));
  // No resolution anywhere.
  im.pixel_m = 0.0;
  im.epsg = 0;
  im.values = {1, 2, 3, 4};
  const std::string bare = Scratch("bare.tif");
  test::WriteHeightImage(bare, im, "GTiff");
  try {
    PlaceHeightmap(Map(0.0, 0, 0), ReadHeightSamples(bare), bare);
    ADD_FAILURE() << "a heightmap without resolution was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("give world.ground.resolution_m"));
  }
}

// Found writing fuzz/heightmap_fuzz.cpp: GDALOpen tried every driver, so a
// "heightmap" could be any of GDAL's formats, among them a VRT naming another
// file, whose bytes were then read as the heights (any file the user can
// read, or a URL through /vsicurl/). Only PNG and TIFF are opened now.
TEST(HeightmapReader, OnlyPngAndTiffAreOpenedNotFilesTheyName) {
  const std::string secret = Scratch("secret.bin");
  {
    std::ofstream out(secret, std::ios::binary);
    out << "0123456789abcdef";  // 8 uint16 samples, were the VRT followed
  }
  const std::string vrt = Scratch("vrt_terrain.png");
  {
    std::ofstream out(vrt, std::ios::binary);
    out << "<VRTDataset rasterXSize=\"4\" rasterYSize=\"2\"><VRTRasterBand dataType=\"UInt16\" "
           "band=\"1\" subClass=\"VRTRawRasterBand\"><SourceFilename relativetoVRT=\"0\">"
        << secret << "</SourceFilename></VRTRasterBand></VRTDataset>\n";
  }
  EXPECT_THAT(ReadError(vrt), AllOf(HasSubstr("vrt_terrain.png: world.ground.file"),
                                    HasSubstr("cannot read it as a PNG or TIFF"),
                                    HasSubstr("gdal_translate -of GTiff")));
  // An ESRI ASCII grid, which GDAL's AAIGrid driver reads as Int32 samples.
  const std::string grid = Scratch("ascii_grid.tif");
  {
    std::ofstream out(grid, std::ios::binary);
    out << "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n3 4\n";
  }
  EXPECT_THAT(ReadError(grid), AllOf(HasSubstr("ascii_grid.tif: world.ground.file"),
                                     HasSubstr("cannot read it as a PNG or TIFF")));
  // The documented formats still read, whatever their extension says.
  test::HeightImage im;
  im.rows = 2;
  im.cols = 2;
  im.values = {1, 2, 3, 4};
  const std::string tif_named_png = Scratch("tiff_named.png");
  test::WriteHeightImage(tif_named_png, im, "GTiff");
  EXPECT_EQ(ReadHeightSamples(tif_named_png).values, im.values);
}

// Found by heightmap_fuzz: a 20 x 1031 float64 TIFF declaring 16 x 67108880
// tiles, for which GDAL allocated one 8.6 GB block before reading a sample.
// Blocks are bounded like the map now; ordinary tiles and strips still read.
TEST(HeightmapReader, BlocksLargerThanAnyMapAreRefusedBeforeGdalAllocatesThem) {
  const std::string oom =
      std::string(GEOLOC_SOURCE_DIR) + "/tests/scenes/data/heightmap_tile_oom.tif";
  EXPECT_THAT(ReadError(oom), AllOf(HasSubstr("heightmap_tile_oom.tif: world.ground.file"),
                                    HasSubstr("blocks (tiles or strips) are 16 x 67108880"),
                                    HasSubstr("gdal_translate -co TILED=YES")));
  test::HeightImage im;
  im.rows = 3;
  im.cols = 20;
  im.type = GDT_Float64;
  for (int i = 0; i < im.rows * im.cols; ++i) im.values.push_back(0.5 * i - 7.0);
  im.creation_options = {"TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256"};  // tiles > the map
  const std::string tiled = Scratch("tiled.tif");
  test::WriteHeightImage(tiled, im, "GTiff");
  EXPECT_EQ(ReadHeightSamples(tiled).values, im.values);
  im.creation_options = {"BLOCKYSIZE=1"};  // one strip per row
  const std::string strips = Scratch("strips.tif");
  test::WriteHeightImage(strips, im, "GTiff");
  EXPECT_EQ(ReadHeightSamples(strips).values, im.values);
}

// A scenario's heightmap is decoded once per file version (the scene mesh
// and the scenario's terrain each load it): the cached terrain is the one an
// uncached read places and presses, and a rewritten file is read again.
TEST(HeightmapReader, AScenarioHeightmapIsDecodedOncePerFileVersion) {
  const std::string png = Scratch("cached.png");
  test::HeightImage im;
  im.rows = 9;
  im.cols = 11;
  for (int i = 0; i < im.rows * im.cols; ++i) im.values.push_back(37.0 * i);
  test::WriteHeightImage(png, im, "PNG");
  Scenario s = LoadScenarioFromString(
      std::string(test::kMinimal) +
          "world:\n  ground: {kind: heightmap, file: cached.png, resolution_m: 2, "
          "height_scale_m: 0.01}\n  tags:\n    - {id: 0, size_m: 1, down_m: -18.5}\n",
      "cached.yaml");
  s.source_path = Scratch("cached.yaml");
  // The tag stands on the centre sample (row 4, column 5: 37 x 49 counts up).
  ASSERT_DOUBLE_EQ(-0.01 * 37.0 * 49, -18.13);
  s.world.tags[0].p_in_nav.z() = -18.13;
  const long long before = HeightmapFilesDecoded();
  const Terrain first = LoadTerrain(s);
  const Terrain second = LoadTerrain(s);
  const HeightGrid unpressed = ReadHeightmap(s);
  EXPECT_EQ(HeightmapFilesDecoded() - before, 1);
  // The same values as a read without the cache.
  HeightGrid expected = PlaceHeightmap(s.world.ground, ReadHeightSamples(png), png);
  EXPECT_EQ(unpressed.down_m, expected.down_m);
  PressTagPads(s.world.tags, &expected);
  EXPECT_EQ(first.grid().down_m, expected.down_m);
  EXPECT_EQ(second.grid().down_m, expected.down_m);
  EXPECT_EQ(first.grid().rows, 9);
  // Rewritten with a row of 5 counts north and south (the centre stays
  // under the tag): decoded again, the new values.
  im.rows = 11;
  im.values.insert(im.values.begin(), im.cols, 5.0);
  im.values.insert(im.values.end(), im.cols, 5.0);
  test::WriteHeightImage(png, im, "PNG");
  const Terrain third = LoadTerrain(s);
  EXPECT_EQ(HeightmapFilesDecoded() - before, 2);
  EXPECT_EQ(third.grid().rows, 11);
  EXPECT_DOUBLE_EQ(third.grid().Down(10, 0), -0.05);
  EXPECT_DOUBLE_EQ(third.grid().Down(1, 0), first.grid().Down(0, 0));
}

}  // namespace
}  // namespace geoloc::scenes
