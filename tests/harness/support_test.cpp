#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "geoloc/harness/evaluation/statistics.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/scenes/geodetic.h"

namespace geoloc::harness {

using scenes::Wgs84;
namespace {

TEST(Statistics, RmsStdMaxOfAKnownSample) {
  const ErrorStats s = Summarize({1.0, -3.0, 2.0});
  EXPECT_EQ(s.count, 3);
  EXPECT_NEAR(s.rms, std::sqrt(14.0 / 3.0), 1e-15);
  EXPECT_NEAR(s.mean, 0.0, 1e-15);
  EXPECT_NEAR(s.std, std::sqrt(14.0 / 2.0), 1e-15);
  EXPECT_EQ(s.max, 3.0);
}

TEST(Statistics, EmptyIsZeroNotNan) {
  const ErrorStats s = Summarize({});
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.rms, 0.0);
  EXPECT_EQ(s.std, 0.0);
}

TEST(Geodetic, OriginAndRoundTrip) {
  const scenes::GeodeticOrigin o{1.2966, 103.7764, 10.0};
  const Wgs84 at_origin = Wgs84FromNed(o, Eigen::Vector3d::Zero());
  EXPECT_NEAR(at_origin.latitude_deg, o.latitude_deg, 1e-12);
  EXPECT_NEAR(at_origin.longitude_deg, o.longitude_deg, 1e-12);
  EXPECT_NEAR(at_origin.height_m, o.height_m, 1e-9);
  const Eigen::Vector3d p(120.0, -35.0, -45.0);
  const Wgs84 w = Wgs84FromNed(o, p);
  EXPECT_GT(w.latitude_deg, o.latitude_deg);    // north is north
  EXPECT_LT(w.longitude_deg, o.longitude_deg);  // west is west
  EXPECT_NEAR(w.height_m, 10.0 + 45.0, 0.01);   // down is down (curvature ~1 mm)
  EXPECT_LT((NedFromWgs84(o, w) - p).norm(), 1e-6);
}

TEST(AtomicFile, WritesWholeAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "geoloc_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.json").string();
  WriteFileAtomically(path, "{\"a\": 1}\n");
  std::ifstream in(path);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "{\"a\": 1}\n");
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, MissingDirectoryIsAClearError) {
  try {
    WriteFileAtomically("/nonexistent-geoloc-dir/x.json", "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-geoloc-dir"), std::string::npos);
  }
}

}  // namespace
}  // namespace geoloc::harness
