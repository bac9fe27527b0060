#include "geoloc/harness/sources/sensor_simulator.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "geoloc/scenes/scenario_loader.h"
#include "geoloc_test/eigen_matchers.h"

namespace geoloc::harness {
namespace {

using test::IsNear;

estimator::NavMeasurement Sample(double t, double north, double yaw) {
  estimator::NavMeasurement m;
  m.time_s = t;
  m.p_in_nav = {north, 0.0, -45.0};
  m.attitude.yaw_rad = yaw;
  return m;
}

TEST(NavTimeline, InterpolatesBetweenSamplesAndIsExactOnThem) {
  const NavTimeline nav({Sample(0.0, 0.0, 0.1), Sample(0.25, 1.0, 0.3)});
  EXPECT_THAT(nav.At(0.25).p_in_nav, IsNear(Eigen::Vector3d(1.0, 0.0, -45.0), 0.0));
  EXPECT_EQ(nav.At(0.25).attitude.yaw_rad, 0.3);
  EXPECT_NEAR(nav.At(0.125).p_in_nav.x(), 0.5, 1e-15);
  EXPECT_NEAR(nav.At(0.125).attitude.yaw_rad, 0.2, 1e-15);
  EXPECT_EQ(nav.At(0.125).time_s, 0.125);
  EXPECT_EQ(nav.At(-1.0).p_in_nav.x(), 0.0);  // clamped
  EXPECT_EQ(nav.At(9.0).p_in_nav.x(), 1.0);
}

TEST(NavTimeline, YawTakesTheShorterArcAcrossPi) {
  const NavTimeline nav({Sample(0.0, 0.0, M_PI - 0.1), Sample(1.0, 0.0, -M_PI + 0.1)});
  EXPECT_NEAR(std::abs(nav.At(0.5).attitude.yaw_rad), M_PI, 1e-12);
}

TEST(SimulateNavigation, NoiseFreeSamplesAreTheTruthPlusTheBias) {
  scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/loiter.yaml");
  s.sensors.sigma_horizontal_m = s.sensors.sigma_baro_m = 0.0;
  s.sensors.sigma_yaw_deg = s.sensors.sigma_pitch_deg = s.sensors.sigma_roll_deg = 0.0;
  const scenes::Trajectory trajectory(s.flight);
  const NavTimeline nav = SimulateNavigation(trajectory, s.sensors, 1, 0);
  for (double t : {0.0, 10.0, 37.5}) {
    const auto truth = trajectory.At(t);
    const auto m = nav.At(t);
    EXPECT_THAT(m.p_in_nav, IsNear(truth.p_in_nav, 1e-12)) << t;
    EXPECT_NEAR(geometry::WrapAngle(m.attitude.yaw_rad - truth.yaw_rad), 30.0 * M_PI / 180, 1e-12);
  }
}

TEST(SimulateNavigation, SameSeedAndRunSameNoiseOtherRunOtherNoise) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  const scenes::Trajectory trajectory(s.flight);
  const auto a = SimulateNavigation(trajectory, s.sensors, 5, 3).At(2.0);
  const auto b = SimulateNavigation(trajectory, s.sensors, 5, 3).At(2.0);
  const auto c = SimulateNavigation(trajectory, s.sensors, 5, 4).At(2.0);
  EXPECT_EQ(a.p_in_nav, b.p_in_nav);
  EXPECT_NE(a.p_in_nav, c.p_in_nav);
}

// The noise model's own truth: each of the six navigation channels is
// N(0, sigma^2) about truth (+ bias for the yaw), white in time, and
// independent of the others and of the next run's; the pixel noise is
// N(0, sigma_px^2) per axis. 40 loiter runs give about 16000 samples a
// channel; every bound is 5 standard errors.
TEST(SimulateNavigation, EachChannelIsWhiteGaussianNoiseIndependentOfTheOthers) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/loiter.yaml");
  const scenes::Trajectory trajectory(s.flight);
  const double deg = M_PI / 180;
  const std::array<double, 6> sigma = {
      s.sensors.sigma_horizontal_m,    s.sensors.sigma_horizontal_m,
      s.sensors.sigma_baro_m,          s.sensors.sigma_yaw_deg * deg,
      s.sensors.sigma_pitch_deg * deg, s.sensors.sigma_roll_deg * deg};
  // Normalised errors z[c] of channel c, sample by sample, run after run.
  auto normalised = [&](std::uint64_t run) {
    std::vector<std::array<double, 6>> z;
    const NavTimeline nav = SimulateNavigation(trajectory, s.sensors, 11, run);
    for (const estimator::NavMeasurement& m : nav.samples()) {
      const scenes::TruthPose t = trajectory.At(m.time_s);
      const Eigen::Vector3d dp = m.p_in_nav - t.p_in_nav;
      const double dyaw =
          geometry::WrapAngle(m.attitude.yaw_rad - t.yaw_rad - s.sensors.yaw_bias_deg * deg);
      const std::array<double, 6> e = {dp.x(),
                                       dp.y(),
                                       dp.z(),
                                       dyaw,
                                       m.attitude.pitch_rad - t.pitch_rad,
                                       m.attitude.roll_rad - t.roll_rad};
      std::array<double, 6> zi;
      for (int c = 0; c < 6; ++c) zi[c] = e[c] / sigma[c];
      z.push_back(zi);
    }
    return z;
  };
  std::vector<std::array<double, 6>> all, next;  // next[i]: the following run's sample i
  for (std::uint64_t run = 0; run < 40; ++run) {
    const auto a = normalised(run), b = normalised(run + 1);
    all.insert(all.end(), a.begin(), a.end());
    next.insert(next.end(), b.begin(), b.end());
  }
  const double n = static_cast<double>(all.size());
  ASSERT_GT(n, 10000);
  const double se_mean = 5 / std::sqrt(n), se_var = 5 * std::sqrt(2 / n),
               se_corr = 5 / std::sqrt(n);
  for (int c = 0; c < 6; ++c) {
    double m1 = 0, m2 = 0, lag = 0, across = 0;
    for (size_t i = 0; i < all.size(); ++i) {
      m1 += all[i][c];
      m2 += all[i][c] * all[i][c];
      if (i + 1 < all.size()) lag += all[i][c] * all[i + 1][c];
      across += all[i][c] * next[i][c];
    }
    EXPECT_NEAR(m1 / n, 0.0, se_mean) << "channel " << c;
    EXPECT_NEAR(m2 / n, 1.0, se_var) << "channel " << c;
    EXPECT_NEAR(lag / n, 0.0, se_corr) << "channel " << c << ": white in time";
    EXPECT_NEAR(across / n, 0.0, se_corr) << "channel " << c << ": independent of the next run";
    for (int d = c + 1; d < 6; ++d) {
      double cross = 0;
      for (const auto& zi : all) cross += zi[c] * zi[d];
      EXPECT_NEAR(cross / n, 0.0, se_corr) << "channels " << c << ", " << d;
    }
  }
}

TEST(PixelNoise, IsGaussianWithSigmaPxOnEachAxisAndTheAxesIndependent) {
  const double sigma_px = 0.7;
  PixelNoise noise(sigma_px, 3, 2);
  const int draws = 100000;
  double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  for (int i = 0; i < draws; ++i) {
    const Eigen::Vector2d d = noise.Draw() / sigma_px;
    su += d.x();
    sv += d.y();
    suu += d.x() * d.x();
    svv += d.y() * d.y();
    suv += d.x() * d.y();
  }
  const double n = draws;
  EXPECT_NEAR(su / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sv / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(suu / n, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(svv / n, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(suv / n, 0.0, 5 / std::sqrt(n));
}

// A run's noise is a function of (seed, run index) alone, drawn from the
// shared generator: the pixel noise is sigma_px times its stream's normals,
// and the same seed and run give it again.
TEST(PixelNoise, IsTheRunsPixelStreamOfTheSharedGenerator) {
  PixelNoise a(0.5, 9, 4), b(0.5, 9, 4), other_run(0.5, 9, 5);
  Random stream = RunRandom(9, 4, NoiseStream::kPixel);
  for (int i = 0; i < 100; ++i) {
    const double u = 0.5 * stream.Gaussian(), v = 0.5 * stream.Gaussian();
    const Eigen::Vector2d da = a.Draw();
    EXPECT_EQ(da, Eigen::Vector2d(u, v)) << i;
    EXPECT_EQ(da, b.Draw()) << i;
    EXPECT_NE(da, other_run.Draw()) << i;
  }
}

}  // namespace
}  // namespace geoloc::harness
