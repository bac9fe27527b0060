// scenario check sizes tags by the cells across their border square without
// loading the AprilTag library (harness::TagBorderCells, a table); the
// library's own families are the truth.
#include <gtest/gtest.h>

#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/renderer/apriltag_family.h"

namespace geoloc {
namespace {

TEST(TagBorderCells, MatchesEveryFamilyTheAprilTagLibraryShips) {
  for (const std::string& name : renderer::AprilTagFamily::KnownNames()) {
    EXPECT_EQ(harness::TagBorderCells(name), renderer::AprilTagFamily(name).width_at_border())
        << name;
  }
  EXPECT_EQ(harness::TagBorderCells("tag36h11"), 8);  // the 8 cells, ~24 px at 3 px
  EXPECT_EQ(harness::TagBorderCells("tag99h99"), 0);
}

}  // namespace
}  // namespace geoloc
