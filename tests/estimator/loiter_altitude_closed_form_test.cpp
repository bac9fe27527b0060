// The closed-form pair solve of EstimateLoiterAltitude (eqs (13)-(14))
// against the 3 x 3 LU formulation it replaced (loiter_altitude_reference.h)
// over many random geometries: loiters like the paper's with noisy
// navigation and pixels, arbitrary rays from arbitrary places (parallel and
// behind-the-camera pairs included), time-ordered and shuffled flights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "geoloc/estimator/relative_altitude.h"
#include "geoloc/geometry/rotation.h"
#include "loiter_altitude_reference.h"
#include "synthetic_geometry.h"

namespace geoloc::estimator {
namespace {

// |got - want| <= 1e-12 max(1, |want|): relative above 1, absolute below.
::testing::AssertionResult Close(const char* what, double got, double want) {
  const double tolerance = 1e-12 * std::max(1.0, std::abs(want));
  if (std::abs(got - want) <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": closed form " << got << ", LU " << want
                                       << ", difference " << got - want << " > " << tolerance;
}

void ExpectSame(const std::vector<Bearing>& bearings, const Eigen::Matrix3d& Rbc, double bias,
                const LoiterAltitudeOptions& o, int* ok_cases) {
  const RelativeAltitudeResult want = test::ReferenceLoiterAltitudeLu(bearings, Rbc, bias, o);
  const RelativeAltitudeResult got = EstimateLoiterAltitude(bearings, Rbc, bias, o);
  ASSERT_EQ(got.status, want.status) << got.message << " / " << want.message;
  EXPECT_EQ(got.message, want.message);
  EXPECT_EQ(got.pairs_used, want.pairs_used);
  EXPECT_EQ(got.pairs_rejected, want.pairs_rejected);
  EXPECT_EQ(got.baseline_threshold_m, want.baseline_threshold_m);
  if (want.status != Status::kOk) return;
  ++*ok_cases;
  EXPECT_TRUE(Close("h_m", got.h_m, want.h_m));
  EXPECT_TRUE(Close("reference_down_m", got.reference_down_m, want.reference_down_m));
  // h_spread_m = sqrt(mean(h^2) - mean(h)^2): the difference cancels to
  // ~1e-16 h^2 whatever solves the pairs, and the square root divides that
  // by 2 h_spread_m, so the spread itself is only as close as that allows
  // (clang's build differed by 1.4e-12 m at spread 0.5 m, h about 100 m).
  // The variance is what both formulations fix to 1e-12 of h^2.
  const double scale = std::max(1.0, want.h_m * want.h_m + want.h_spread_m * want.h_spread_m);
  EXPECT_NEAR(got.h_spread_m * got.h_spread_m, want.h_spread_m * want.h_spread_m, 1e-12 * scale);
}

TEST(LoiterAltitudeClosedForm, MatchesTheLuSolveOnNoisyLoiters) {
  std::mt19937_64 rng(20180614);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  int ok_cases = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const double altitude_m = 20.0 + 100.0 * u(rng);
    const double radius_m = 40.0 + 120.0 * u(rng);
    const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(
        geometry::CameraMount::kSide, (20.0 + 50.0 * u(rng)) * M_PI / 180);
    const Eigen::Vector3d goi(10.0 * g(rng), 10.0 * g(rng), 5.0 * g(rng));
    const double bias = (60.0 * u(rng) - 30.0) * M_PI / 180;
    std::vector<Bearing> bearings = test::ExactBearings(test::LoiterFrames(altitude_m, radius_m),
                                                        Rbc, goi, bias, 40.0 * M_PI / 180);
    // Navigation and pixel noise of the paper's order (Sec. IV).
    for (Bearing& b : bearings) {
      b.nav.p_in_nav += Eigen::Vector3d(0.6 * g(rng), 0.6 * g(rng), 1.5 * g(rng));
      b.nav.attitude.pitch_rad += 0.02 * g(rng);
      b.nav.attitude.roll_rad += 0.02 * g(rng);
      b.xy_image += Eigen::Vector2d(g(rng), g(rng)) / 1910.0;
    }
    LoiterAltitudeOptions o;
    o.l2 = trial % 3 == 0 ? 0 : 1 + static_cast<int>(u(rng) * bearings.size());
    const double estimate = bias + 0.05 * g(rng);
    ExpectSame(bearings, Rbc, estimate, o, &ok_cases);
    // The same flight shuffled: the pairs are tested one by one.
    std::shuffle(bearings.begin(), bearings.end(), rng);
    ExpectSame(bearings, Rbc, estimate, o, &ok_cases);
  }
  EXPECT_GT(ok_cases, 100);
}

TEST(LoiterAltitudeClosedForm, MatchesTheLuSolveOnArbitraryRays) {
  std::mt19937_64 rng(1410);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ok_cases = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 2 + static_cast<int>((u(rng) + 1.0) * 30.0);
    std::vector<Bearing> bearings(n);
    double t = 0.0;
    for (int i = 0; i < n; ++i) {
      Bearing& b = bearings[i];
      // Repeated times (no baseline) and, one trial in four, unordered ones.
      t += trial % 4 == 0 ? 5.0 * u(rng) : (i % 5 == 0 ? 0.0 : 1.0 + u(rng));
      b.nav.time_s = t;
      b.nav.p_in_nav = Eigen::Vector3d(200.0 * u(rng), 200.0 * u(rng), -50.0 + 40.0 * u(rng));
      b.nav.attitude = {M_PI * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
      b.xy_image = Eigen::Vector2d(u(rng), u(rng));
      // Nearly repeated views: pairs near the parallel bound.
      if (i > 0 && trial % 3 == 0) {
        b.nav.attitude = bearings[i - 1].nav.attitude;
        b.xy_image = bearings[i - 1].xy_image + Eigen::Vector2d(0.02 * u(rng), 0.02 * u(rng));
      }
    }
    const Eigen::Matrix3d Rbc = geometry::RotationBodyFromCamera(
        trial % 2 ? geometry::CameraMount::kSide : geometry::CameraMount::kForward,
        M_PI / 4 * (1.0 + 0.5 * u(rng)));
    LoiterAltitudeOptions o;
    o.l2 = 1 + trial % 7;
    o.speed_mps = 1.0 + std::abs(u(rng));
    o.min_ray_angle_rad = (1.0 + 2.0 * std::abs(u(rng))) * M_PI / 180;
    ExpectSame(bearings, Rbc, 0.5 * u(rng), o, &ok_cases);
  }
  EXPECT_GT(ok_cases, 200);
}

}  // namespace
}  // namespace geoloc::estimator
