// Orbit flights against analytic truth: on the circle at every time, the
// duration of N turns, the direction, the bank, and the bank-limit error.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "geoloc/scenes/flight_path.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::scenes {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

FlightSpec Orbit(ArcDirection direction) {
  FlightSpec f;
  f.path = PathKind::kOrbit;
  f.altitude_m = 60.0;
  f.speed_mps = 12.0;
  f.orbit.center_north_m = 30.0;
  f.orbit.center_east_m = -40.0;
  f.orbit.radius_m = 80.0;
  f.orbit.start_angle_deg = 90.0;  // starts east of the centre
  f.orbit.direction = direction;
  f.orbit.turns = 1.5;
  return f;
}

TEST(OrbitPath, FliesTheCircleForItsTurns) {
  const Trajectory orbit(Orbit(ArcDirection::kClockwise));
  EXPECT_NEAR(orbit.duration_s(), 2 * kPi * 80.0 * 1.5 / 12.0, 1e-9);
  const Eigen::Vector2d center(30.0, -40.0);
  for (double t = 0.0; t <= orbit.duration_s(); t += 1.3) {
    const TruthPose p = orbit.At(t);
    EXPECT_NEAR((p.p_in_nav.head<2>() - center).norm(), 80.0, 1e-9) << t;
    EXPECT_NEAR(p.p_in_nav.z(), -60.0, 0.0);
    EXPECT_NEAR(p.v_in_nav.norm(), 12.0, 1e-9);
    // The velocity is tangent to the circle.
    EXPECT_NEAR(p.v_in_nav.head<2>().dot(p.p_in_nav.head<2>() - center), 0.0, 1e-9);
  }
  // Start east of the centre; a clockwise orbit seen from above then goes south.
  const TruthPose start = orbit.At(0.0);
  EXPECT_NEAR((start.p_in_nav - Eigen::Vector3d(30, 40, -60)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(start.v_in_nav.x(), -12.0, 1e-9);
  EXPECT_NEAR(std::abs(start.yaw_rad), kPi, 1e-9);
  // After a quarter turn it is south of the centre.
  const TruthPose quarter = orbit.At(0.25 * 2 * kPi * 80.0 / 12.0);
  EXPECT_NEAR((quarter.p_in_nav - Eigen::Vector3d(-50, -40, -60)).norm(), 0.0, 1e-9);

  const TruthPose ccw = Trajectory(Orbit(ArcDirection::kCounterClockwise)).At(0.0);
  EXPECT_NEAR(ccw.v_in_nav.x(), 12.0, 1e-9);
  EXPECT_NEAR(ccw.yaw_rad, 0.0, 1e-9);
}

TEST(OrbitPath, DurationInSecondsAndBank) {
  FlightSpec f = Orbit(ArcDirection::kCounterClockwise);
  f.orbit.turns = 0.0;
  f.orbit.duration_s = 33.0;
  f.bank = true;
  const Trajectory orbit(f);
  EXPECT_DOUBLE_EQ(orbit.duration_s(), 33.0);
  // Left turn: left wing down, atan(v^2 / (g r)).
  EXPECT_NEAR(orbit.At(10.0).roll_rad, -std::atan(144.0 / (9.80665 * 80.0)), 1e-12);
}

TEST(OrbitPath, RadiusTighterThanTheBankLimitIsAnError) {
  FlightSpec f = Orbit(ArcDirection::kClockwise);
  f.speed_mps = 30.0;  // r_min at 30 deg: 900 / (9.80665 tan 30) = 159 m
  EXPECT_THAT(BuildFlightPath(f).problem,
              HasSubstr("flight.orbit.radius_m (80 m) is tighter than the 158.958 m turn radius"));
  f.bank_limit_deg = 60.0;  // 53 m
  EXPECT_EQ(BuildFlightPath(f).problem, "");
}

}  // namespace
}  // namespace geoloc::scenes
