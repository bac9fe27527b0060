#include "geoloc/harness/imaging/detection_match.h"

#include <gtest/gtest.h>

namespace geoloc::harness {
namespace {

AprilTagDetection Detection(const std::string& family, int id, int hamming, double u) {
  AprilTagDetection d;
  d.family = family;
  d.id = id;
  d.hamming = hamming;
  d.centre_px = Eigen::Vector2d(u, 2.0 * u);
  for (int k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(u + k, u - k);
  return d;
}

TEST(DetectionMatch, TheTagIsItsFamilyAndId) {
  const std::vector<AprilTagDetection> found = {
      Detection("tag36h11", 3, 0, 10.0), Detection("tag25h9", 7, 0, 20.0),
      Detection("tag36h11", 7, 1, 30.0), Detection("tag36h11", 8, 0, 40.0)};
  PointSighting s;
  ASSERT_TRUE(MatchTagDetection(found, "tag36h11", 7, 2, &s));
  EXPECT_TRUE(s.detected);
  EXPECT_EQ(s.measured_px, Eigen::Vector2d(30.0, 60.0));  // not tag25h9's id 7
  EXPECT_TRUE(s.detected_corners);
  EXPECT_EQ(s.detected_corners_px[3], Eigen::Vector2d(33.0, 27.0));
  EXPECT_EQ(s.failure, "");
}

TEST(DetectionMatch, TheLastListedOfTwoIsTheTags) {
  const std::vector<AprilTagDetection> found = {Detection("tag36h11", 5, 0, 10.0),
                                                Detection("tag36h11", 5, 0, 50.0)};
  PointSighting s;
  ASSERT_TRUE(MatchTagDetection(found, "tag36h11", 5, 0, &s));
  EXPECT_EQ(s.measured_px.x(), 50.0);
}

TEST(DetectionMatch, OverMaxHammingIsRefusedAtMaxHammingKept) {
  const std::vector<AprilTagDetection> found = {Detection("tag36h11", 5, 2, 10.0)};
  PointSighting over;
  ASSERT_TRUE(MatchTagDetection(found, "tag36h11", 5, 1, &over));
  EXPECT_FALSE(over.detected);
  EXPECT_FALSE(over.detected_corners);
  EXPECT_EQ(over.failure, "high_hamming");
  PointSighting at;
  ASSERT_TRUE(MatchTagDetection(found, "tag36h11", 5, 2, &at));
  EXPECT_TRUE(at.detected);
}

TEST(DetectionMatch, NoneOfTheFamilyAndIdLeavesTheSightingAsItWas) {
  const std::vector<AprilTagDetection> found = {Detection("tag36h11", 4, 0, 10.0),
                                                Detection("tag16h5", 5, 0, 10.0)};
  PointSighting s;
  s.failure = "set by the caller";
  EXPECT_FALSE(MatchTagDetection(found, "tag36h11", 5, 2, &s));
  EXPECT_FALSE(s.detected);
  EXPECT_EQ(s.failure, "set by the caller");
  EXPECT_FALSE(MatchTagDetection({}, "tag36h11", 5, 2, &s));
}

}  // namespace
}  // namespace geoloc::harness
