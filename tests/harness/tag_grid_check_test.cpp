// CheckTagView checks its options before anything renders, in the options'
// words (the CLI's `geoloc check --threads` has its own message).
#include "geoloc/harness/tag_grid_check.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace geoloc::harness {
namespace {

TEST(TagCheckOptions, CheckedAtTheEntryPoint) {
  AprilTagDetector detector;
  TagCheckOptions bad;
  bad.threads = 0;
  ASSERT_FALSE(bad.Check().empty());
  try {
    CheckTagView(renderer::TagViewCase{}, bad, detector);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "TagCheckOptions: threads must be >= 1");
  }
}

}  // namespace
}  // namespace geoloc::harness
