#include "geoloc/harness/evaluation/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace geoloc::harness {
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

}  // namespace
}  // namespace geoloc::harness
