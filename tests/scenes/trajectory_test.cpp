#include "geoloc/scenes/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace geoloc::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Rad(double deg) { return deg * kPi / 180.0; }

FlightSpec Line(double heading_deg) {
  FlightSpec f;
  f.path = PathKind::kLine;
  f.altitude_m = 45.0;
  f.speed_mps = 3.44;
  f.line.start_north_m = -100.0;
  f.line.start_east_m = 7.0;
  f.line.heading_deg = heading_deg;
  f.line.length_m = 115.0;
  return f;
}

FlightSpec Arc(ArcDirection direction) {
  FlightSpec f;
  f.path = PathKind::kArc;
  f.altitude_m = 45.0;
  f.speed_mps = 3.44;
  f.arc.center_north_m = 10.0;
  f.arc.center_east_m = -20.0;
  f.arc.radius_m = 73.0;
  f.arc.start_angle_deg = 270.0;
  f.arc.sweep_deg = 270.0;
  f.arc.direction = direction;
  return f;
}

// Body y (right wing) in NED for a level pose.
Eigen::Vector3d RightOf(const TruthPose& pose) {
  return {-std::sin(pose.yaw_rad), std::cos(pose.yaw_rad), 0.0};
}

TEST(Trajectory, LineMovesAlongTheHeading) {
  const Trajectory north(Line(0.0));
  EXPECT_DOUBLE_EQ(north.duration_s(), 115.0 / 3.44);
  const TruthPose pose = north.At(10.0);
  EXPECT_DOUBLE_EQ(pose.time_s, 10.0);
  EXPECT_NEAR((pose.p_in_nav - Eigen::Vector3d(-100.0 + 34.4, 7.0, -45.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pose.v_in_nav - Eigen::Vector3d(3.44, 0.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(pose.yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(pose.pitch_rad, 0.0);
  EXPECT_DOUBLE_EQ(pose.roll_rad, 0.0);

  const TruthPose east = Trajectory(Line(90.0)).At(10.0);
  EXPECT_NEAR((east.p_in_nav - Eigen::Vector3d(-100.0, 7.0 + 34.4, -45.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(east.yaw_rad, kPi / 2, 1e-15);

  const TruthPose north_east = Trajectory(Line(45.0)).At(1.0);
  const double step = 3.44 / std::sqrt(2.0);
  EXPECT_NEAR(north_east.p_in_nav.x(), -100.0 + step, 1e-12);
  EXPECT_NEAR(north_east.p_in_nav.y(), 7.0 + step, 1e-12);
}

TEST(Trajectory, YawIsWrappedToMinusPiPi) {
  EXPECT_NEAR(Trajectory(Line(180.0)).At(0).yaw_rad, kPi, 1e-15);
  EXPECT_NEAR(Trajectory(Line(-180.0)).At(0).yaw_rad, kPi, 1e-15);
  EXPECT_NEAR(Trajectory(Line(270.0)).At(0).yaw_rad, -kPi / 2, 1e-15);
  EXPECT_NEAR(Trajectory(Line(-90.0)).At(0).yaw_rad, -kPi / 2, 1e-15);
  EXPECT_NEAR(Trajectory(Line(720.0 + 30.0)).At(0).yaw_rad, Rad(30.0), 1e-14);
}

TEST(Trajectory, TimeIsClampedToTheFlight) {
  const FlightSpec f = Line(0.0);
  const Trajectory line(f);
  const TruthPose before = line.At(-5.0);
  EXPECT_DOUBLE_EQ(before.time_s, 0.0);
  EXPECT_NEAR((before.p_in_nav - Eigen::Vector3d(-100.0, 7.0, -45.0)).norm(), 0.0, 1e-12);
  const TruthPose after = line.At(1e6);
  EXPECT_DOUBLE_EQ(after.time_s, line.duration_s());
  EXPECT_NEAR((after.p_in_nav - Eigen::Vector3d(15.0, 7.0, -45.0)).norm(), 0.0, 1e-9);

  const Trajectory arc(Arc(ArcDirection::kClockwise));
  EXPECT_DOUBLE_EQ(arc.At(arc.duration_s() + 50.0).time_s, arc.duration_s());
  EXPECT_NEAR((arc.At(1e9).p_in_nav - arc.At(arc.duration_s()).p_in_nav).norm(), 0.0, 1e-12);
}

TEST(Trajectory, ArcStaysOnTheCircleAndFollowsItsTangent) {
  for (const ArcDirection direction : {ArcDirection::kClockwise, ArcDirection::kCounterClockwise}) {
    const FlightSpec f = Arc(direction);
    const Trajectory arc(f);
    EXPECT_NEAR(arc.duration_s(), 73.0 * Rad(270.0) / 3.44, 1e-12);
    const Eigen::Vector3d centre(10.0, -20.0, -45.0);
    for (int n = 0; n <= 50; ++n) {
      const TruthPose pose = arc.At(arc.duration_s() * n / 50.0);
      const Eigen::Vector3d from_centre = pose.p_in_nav - centre;
      EXPECT_NEAR(pose.p_in_nav.z(), -45.0, 1e-12);
      EXPECT_NEAR(from_centre.norm(), 73.0, 1e-9);
      EXPECT_NEAR(pose.v_in_nav.norm(), 3.44, 1e-12);
      EXPECT_NEAR(pose.v_in_nav.dot(from_centre), 0.0, 1e-9);
      const double yaw_of_velocity = std::atan2(pose.v_in_nav.y(), pose.v_in_nav.x());
      EXPECT_NEAR(std::remainder(pose.yaw_rad - yaw_of_velocity, 2 * kPi), 0.0, 1e-12);
      EXPECT_GT(pose.yaw_rad, -kPi);
      EXPECT_LE(pose.yaw_rad, kPi);
      // Clockwise: the centre is on the right; counterclockwise: on the left.
      const double right = (centre - pose.p_in_nav).dot(RightOf(pose));
      EXPECT_NEAR(right, direction == ArcDirection::kClockwise ? 73.0 : -73.0, 1e-9);
      EXPECT_DOUBLE_EQ(pose.pitch_rad, 0.0);
      EXPECT_DOUBLE_EQ(pose.roll_rad, 0.0);
    }
  }
}

TEST(Trajectory, ClockwiseArcBearingGrowsAtSpeedOverRadius) {
  const Trajectory arc(Arc(ArcDirection::kClockwise));
  // Starts west of the centre heading north.
  const TruthPose start = arc.At(0.0);
  EXPECT_NEAR(start.p_in_nav.x(), 10.0, 1e-12);
  EXPECT_NEAR(start.p_in_nav.y(), -20.0 - 73.0, 1e-12);
  EXPECT_NEAR(start.yaw_rad, 0.0, 1e-12);
  // A quarter turn later it is north of the centre heading east.
  const double quarter_s = Rad(90.0) * 73.0 / 3.44;
  const TruthPose quarter = arc.At(quarter_s);
  EXPECT_NEAR(quarter.p_in_nav.x(), 10.0 + 73.0, 1e-9);
  EXPECT_NEAR(quarter.p_in_nav.y(), -20.0, 1e-9);
  EXPECT_NEAR(quarter.yaw_rad, kPi / 2, 1e-12);
  // After the 270 degree sweep it is south of the centre heading west.
  const TruthPose end = arc.At(arc.duration_s());
  EXPECT_NEAR(end.p_in_nav.x(), 10.0 - 73.0, 1e-9);
  EXPECT_NEAR(end.p_in_nav.y(), -20.0, 1e-9);
  EXPECT_NEAR(end.yaw_rad, -kPi / 2, 1e-12);
}

TEST(Trajectory, CounterClockwiseArcBearingDecreases) {
  const Trajectory arc(Arc(ArcDirection::kCounterClockwise));
  // Starts west of the centre heading south.
  EXPECT_NEAR(std::abs(arc.At(0.0).yaw_rad), kPi, 1e-12);
  const TruthPose quarter = arc.At(Rad(90.0) * 73.0 / 3.44);
  EXPECT_NEAR(quarter.p_in_nav.x(), 10.0 - 73.0, 1e-9);  // south of the centre
  EXPECT_NEAR(quarter.p_in_nav.y(), -20.0, 1e-9);
  EXPECT_NEAR(quarter.yaw_rad, kPi / 2, 1e-12);  // heading east
}

}  // namespace
}  // namespace geoloc::scenes
