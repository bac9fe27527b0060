// Waypoint flights against analytic truth: positions on the legs and on the
// fillet arcs, the turn radius from the bank limit, the climb along a leg,
// continuity of position and heading at every join (finite differences of
// position match v_in_nav), and the errors that name the waypoint.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "geoloc/scenes/flight_path.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::scenes {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;

Waypoint At(double north_m, double east_m) {
  Waypoint w;
  w.north_m = north_m;
  w.east_m = east_m;
  return w;
}

// North 100 m, then a right turn of 90 deg and east 100 m, at 10 m/s.
FlightSpec LShape() {
  FlightSpec f;
  f.path = PathKind::kWaypoints;
  f.altitude_m = 40.0;
  f.speed_mps = 10.0;
  f.bank_limit_deg = 30.0;
  f.waypoints.points = {At(0, 0), At(100, 0), At(100, 100)};
  return f;
}

double TurnRadius(double v, double bank_deg) {
  return v * v / (kG * std::tan(bank_deg * kPi / 180));
}

TEST(WaypointPath, RightAngleTurnIsAFilletOfTheBankLimitsRadius) {
  const FlightSpec f = LShape();
  const Trajectory trajectory(f);
  const double r = TurnRadius(10.0, 30.0);  // 17.66 m
  ASSERT_EQ(trajectory.path().segments.size(), 3u);
  const PathSegment& fillet = trajectory.path().segments[1];
  EXPECT_EQ(fillet.kind, PathSegment::Kind::kArc);
  EXPECT_NEAR(fillet.radius_m, r, 1e-12);
  // A 90 deg turn cuts r tan(45 deg) = r off each leg; the arc is a quarter circle.
  const double leg_s = (100.0 - r) / 10.0;
  EXPECT_NEAR(trajectory.duration_s(), 2 * leg_s + 0.5 * kPi * r / 10.0, 1e-9);

  // On the first leg: straight north.
  TruthPose p = trajectory.At(5.0);
  EXPECT_NEAR((p.p_in_nav - Eigen::Vector3d(50, 0, -40)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(p.yaw_rad, 0.0, 1e-12);
  // Half way round the turn: 45 deg from the centre (100 - r, r).
  p = trajectory.At(leg_s + 0.25 * kPi * r / 10.0);
  const Eigen::Vector3d mid(100 - r + r / std::sqrt(2.0), r - r / std::sqrt(2.0), -40);
  EXPECT_NEAR((p.p_in_nav - mid).norm(), 0.0, 1e-9);
  EXPECT_NEAR(p.yaw_rad, kPi / 4, 1e-9);
  EXPECT_NEAR(p.v_in_nav.norm(), 10.0, 1e-9);
  // On the second leg: east along north = 100.
  p = trajectory.At(leg_s + 0.5 * kPi * r / 10.0 + 3.0);
  EXPECT_NEAR((p.p_in_nav - Eigen::Vector3d(100, r + 30, -40)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(p.yaw_rad, kPi / 2, 1e-9);
  // The end is the last waypoint.
  p = trajectory.At(trajectory.duration_s());
  EXPECT_NEAR((p.p_in_nav - Eigen::Vector3d(100, 100, -40)).norm(), 0.0, 1e-9);
}

TEST(WaypointPath, LeftTurnsCurveTheOtherWay) {
  FlightSpec f = LShape();
  f.waypoints.points = {At(0, 0), At(100, 0), At(100, -100)};
  const Trajectory trajectory(f);
  const double r = TurnRadius(10.0, 30.0);
  const double leg_s = (100.0 - r) / 10.0;
  const TruthPose p = trajectory.At(leg_s + 0.25 * kPi * r / 10.0);
  const Eigen::Vector3d mid(100 - r + r / std::sqrt(2.0), -(r - r / std::sqrt(2.0)), -40);
  EXPECT_NEAR((p.p_in_nav - mid).norm(), 0.0, 1e-9);
  EXPECT_NEAR(p.yaw_rad, -kPi / 4, 1e-9);
}

TEST(WaypointPath, CoordinatedBankIsTheBankLimitInTheTurnsOnly) {
  FlightSpec f = LShape();
  f.bank = true;
  f.waypoints.points = {At(0, 0), At(100, 0), At(100, 100), At(0, 100)};
  const Trajectory trajectory(f);
  for (const PathSegment& s : trajectory.path().segments) {
    const TruthPose p = trajectory.At(s.start_time_s + 0.5 * s.duration_s);
    if (s.kind == PathSegment::Kind::kArc) {
      // roll = atan(v^2 / (g r)) with r = v^2 / (g tan(30 deg)): 30 deg,
      // right wing down in these right turns.
      EXPECT_NEAR(p.roll_rad, 30.0 * kPi / 180.0, 1e-12);
    } else {
      EXPECT_EQ(p.roll_rad, 0.0);
    }
    EXPECT_EQ(p.pitch_rad, 0.0);
  }
  f.bank = false;
  const Trajectory level(f);
  EXPECT_EQ(level.At(0.5 * level.duration_s()).roll_rad, 0.0);
}

// Every join: position continuous, heading continuous, and the central
// difference of position equals the sampled velocity along the whole flight.
TEST(WaypointPath, PositionAndHeadingAreContinuousAndMatchTheVelocity) {
  FlightSpec f;
  f.path = PathKind::kWaypoints;
  f.altitude_m = 50.0;
  f.speed_mps = 8.0;
  f.bank_limit_deg = 25.0;
  f.waypoints.points = {At(0, 0), At(120, 30), At(150, 160), At(40, 200), At(-20, 90)};
  f.waypoints.points[2].altitude_m = 60.0;  // climb on leg 1, descend on leg 2
  f.waypoints.points[3].altitude_m = 55.0;
  f.waypoints.points[1].speed_mps = 12.0;  // faster on leg 1
  f.waypoints.max_climb_rate_mps = 3.0;
  const Trajectory trajectory(f);
  const auto& segments = trajectory.path().segments;
  ASSERT_EQ(segments.size(), 7u);  // 4 legs, 3 fillets
  for (size_t k = 1; k < segments.size(); ++k) {
    const double t = segments[k].start_time_s;
    const double eps = 1e-7;
    const TruthPose before = trajectory.At(t - eps);
    const TruthPose after = trajectory.At(t + eps);
    EXPECT_LT((before.p_in_nav - after.p_in_nav).norm(), 1e-5) << "join " << k;
    EXPECT_LT(std::abs(std::remainder(before.yaw_rad - after.yaw_rad, 2 * kPi)), 1e-6)
        << "join " << k;
  }
  const double h = 1e-4;
  for (double t = h; t < trajectory.duration_s() - h; t += 0.37) {
    const TruthPose p = trajectory.At(t);
    // Inside a segment (a join is a kink of the speed, not of the position).
    bool near_join = false;
    for (const PathSegment& s : segments) near_join |= std::abs(t - s.start_time_s) < 2 * h;
    if (near_join) continue;
    const Eigen::Vector3d fd =
        (trajectory.At(t + h).p_in_nav - trajectory.At(t - h).p_in_nav) / (2 * h);
    EXPECT_LT((fd - p.v_in_nav).norm(), 1e-5) << "t = " << t;
    // Yaw along the ground velocity (no wind), pitch the flight-path angle.
    EXPECT_NEAR(std::remainder(p.yaw_rad - std::atan2(p.v_in_nav.y(), p.v_in_nav.x()), 2 * kPi),
                0.0, 1e-12);
    EXPECT_NEAR(p.pitch_rad, std::atan2(-p.v_in_nav.z(), p.v_in_nav.head<2>().norm()), 1e-12);
  }
  // The altitudes of the waypoints are reached on the fillets (level turns).
  EXPECT_NEAR(trajectory.At(segments[1].start_time_s + 0.5 * segments[1].duration_s).p_in_nav.z(),
              -50.0, 1e-9);
  EXPECT_NEAR(trajectory.At(segments[3].start_time_s + 0.5 * segments[3].duration_s).p_in_nav.z(),
              -60.0, 1e-9);
  EXPECT_NEAR(trajectory.At(segments[5].start_time_s + 0.5 * segments[5].duration_s).p_in_nav.z(),
              -55.0, 1e-9);
  // Leg 1 and the fillet that ends it at 12 m/s, leg 2 at 8 m/s again.
  EXPECT_EQ(segments[2].speed_mps, 12.0);
  EXPECT_EQ(segments[3].speed_mps, 12.0);
  EXPECT_EQ(segments[4].speed_mps, 8.0);
}

TEST(WaypointPath, ClimbIsAConstantFlightPathAngleAlongTheLeg) {
  FlightSpec f;
  f.path = PathKind::kWaypoints;
  f.speed_mps = 10.0;
  f.waypoints.points = {At(0, 0), At(200, 0)};
  f.waypoints.points[0].altitude_m = 40.0;
  f.waypoints.points[1].altitude_m = 50.0;
  const Trajectory trajectory(f);
  EXPECT_NEAR(trajectory.duration_s(), 20.0, 1e-12);
  const TruthPose mid = trajectory.At(10.0);
  EXPECT_NEAR((mid.p_in_nav - Eigen::Vector3d(100, 0, -45)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(mid.v_in_nav.z(), -0.5, 1e-12);  // 10 m over 20 s, up
  EXPECT_NEAR(mid.pitch_rad, std::atan(10.0 / 200.0), 1e-12);
  EXPECT_TRUE(trajectory.path().Climbs());
}

std::string Problem(const FlightSpec& f) { return BuildFlightPath(f).problem; }

TEST(WaypointPath, UnflyableInputIsAnErrorNamingTheWaypoint) {
  FlightSpec f = LShape();
  // Too close for the turn: at 30 m/s the radius is 159 m.
  f.waypoints.points[0].speed_mps = 30.0;
  EXPECT_THAT(Problem(f), HasSubstr("flight.waypoints.points[0] to flight.waypoints.points[1]: "
                                    "the leg is 100 m long, too short for the turns"));
  f = LShape();
  f.waypoints.points = {At(0, 0), At(100, 0), At(0, 0)};
  EXPECT_THAT(Problem(f), HasSubstr("flight.waypoints.points[1]: the track reverses"));
  f.waypoints.points = {At(0, 0), At(0, 0), At(10, 0)};
  EXPECT_THAT(Problem(f), HasSubstr("flight.waypoints.points[0] and flight.waypoints.points[1] "
                                    "are at the same place"));
  f.waypoints.points = {At(0, 0)};
  EXPECT_THAT(Problem(f), HasSubstr("needs at least 2"));
  f.waypoints.points = {At(0, 0), At(100, 0)};
  f.waypoints.points[1].altitude_m = 80.0;  // 40 m over 100 m: 21.8 deg
  EXPECT_THAT(Problem(f), HasSubstr("over flight.waypoints.max_flight_path_angle_deg 10"));
  f.waypoints.points[1].altitude_m = 50.0;  // 5.7 deg but 1 m/s at 10 m/s
  f.waypoints.max_climb_rate_mps = 0.5;
  EXPECT_THAT(Problem(f), HasSubstr("needs 1 m/s vertical speed, over "
                                    "flight.waypoints.max_climb_rate_mps 0.5"));
}

// The bank limit sets the radius: halving tan(bank) doubles it.
TEST(WaypointPath, TurnRadiusFollowsTheBankLimit) {
  for (double bank_deg : {10.0, 30.0, 45.0, 60.0}) {
    FlightSpec f = LShape();
    f.bank_limit_deg = bank_deg;
    const Trajectory trajectory(f);
    EXPECT_NEAR(trajectory.path().segments[1].radius_m, TurnRadius(10.0, bank_deg), 1e-9);
    EXPECT_NEAR(CoordinatedTurnRadius(10.0, bank_deg * kPi / 180), TurnRadius(10.0, bank_deg),
                1e-12);
  }
}

}  // namespace
}  // namespace geoloc::scenes
