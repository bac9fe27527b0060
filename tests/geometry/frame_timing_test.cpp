#include "geoloc/geometry/frame_timing.h"

#include <gtest/gtest.h>

#include <cmath>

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

// The definition: the k in [0, count) whose t_k = k / rate is nearest
// time_s, the later one on a tie. Rates that are powers of two make t_k and
// the halfway times exact, so the ties are ties.
int NearestByDistance(double time_s, double rate_hz, int count) {
  int best = 0;
  for (int k = 1; k < count; ++k) {
    if (std::abs(time_s - k / rate_hz) <= std::abs(time_s - best / rate_hz)) best = k;
  }
  return best;
}

TEST(FrameTiming, NearestSampleIsTheNearestLaterOnATie) {
  for (const double rate_hz : {1.0, 4.0, 8.0, 0.5}) {
    const int count = 41;
    for (int step = -40; step <= 4 * 50; ++step) {
      const double t = step / (4.0 * rate_hz);  // samples, quarters and halves between them
      ASSERT_EQ(NearestSample(t, rate_hz, count), NearestByDistance(t, rate_hz, count))
          << "t = " << t << " at " << rate_hz << " Hz";
    }
  }
  EXPECT_EQ(NearestSample(0.125, 4.0, 10), 1);  // halfway between t_0 and t_1: the later
  EXPECT_EQ(NearestSample(0.375, 4.0, 10), 2);
  EXPECT_EQ(NearestSample(0.12, 4.0, 10), 0);
}

TEST(FrameTiming, NearestSampleOutsideTheFlightIsTheFirstOrLast) {
  EXPECT_EQ(NearestSample(-3.0, 10.0, 5), 0);
  EXPECT_EQ(NearestSample(-0.04, 10.0, 5), 0);
  // A flight of 0.46 s at 10 Hz has t_0 .. t_4 = 0.4 s; its end, 0.46 s,
  // rounds to 5, past the last sample: the last is the nearest there is.
  EXPECT_EQ(SampleCount(0.46, 10.0), 5);
  EXPECT_EQ(NearestSample(0.46, 10.0, SampleCount(0.46, 10.0)), 4);
  EXPECT_EQ(NearestSample(1e9, 10.0, 5), 4);
  EXPECT_EQ(NearestSample(0.0, 10.0, 1), 0);
}

TEST(FrameTiming, NearestSampleAtNonBinaryRatesIsWithinHalfAPeriod) {
  for (const double rate_hz : {3.0, 7.0, 29.97, 30.0}) {
    for (int step = 0; step < 3000; ++step) {
      const double t = step * 0.0137;
      const int k = NearestSample(t, rate_hz, 1000000);
      ASSERT_LE(std::abs(t - SampleTime(k, rate_hz)), 0.5 / rate_hz + 1e-12) << t;
    }
  }
}

}  // namespace
}  // namespace geoloc::geometry
