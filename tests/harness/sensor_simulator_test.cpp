#include "geoloc/harness/sensor_simulator.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace geoloc::harness
