#include "geoloc/geometry/frame_timing.h"

#include <gtest/gtest.h>

namespace geoloc::geometry {
namespace {

// The truth is integer arithmetic: a flight of exactly n periods has n + 1
// samples (both ends), and one a fraction of a period longer or shorter has
// the count of the whole periods in it, whatever the rounding of
// duration * rate in double (n / rate * rate is not always n).
TEST(FrameTiming, CountsWholePeriodsWhateverTheRounding) {
  for (const double rate_hz : {1.0, 3.0, 4.0, 7.0, 10.0, 29.97, 30.0, 1000.0}) {
    for (int n = 0; n <= 5000; ++n) {
      ASSERT_EQ(SampleCount(n / rate_hz, rate_hz), n + 1) << n << " periods at " << rate_hz;
      ASSERT_EQ(SampleCount((n + 0.5) / rate_hz, rate_hz), n + 1) << n << ".5 at " << rate_hz;
      if (n > 0) {
        ASSERT_EQ(SampleCount((n - 0.5) / rate_hz, rate_hz), n) << n << "-.5 at " << rate_hz;
      }
    }
  }
}

TEST(FrameTiming, SampleKIsAtKOverTheRate) {
  EXPECT_EQ(SampleTime(0, 4.0), 0.0);
  EXPECT_EQ(SampleTime(10, 4.0), 2.5);
  EXPECT_DOUBLE_EQ(SampleTime(2997, 29.97), 100.0);
}

}  // namespace
}  // namespace geoloc::geometry
