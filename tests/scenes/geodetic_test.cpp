#include "geoloc/scenes/geodetic.h"

#include <gtest/gtest.h>

namespace geoloc::scenes {
namespace {

TEST(Geodetic, OriginAndRoundTrip) {
  const GeodeticOrigin o{1.2966, 103.7764, 10.0};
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

}  // namespace
}  // namespace geoloc::scenes
