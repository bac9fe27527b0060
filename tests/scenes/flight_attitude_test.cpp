// The attitude that follows the path: the crab angle in a wind, the seeded
// jitter, and the paper's line and arc, whose poses must stay the bits of
// their closed forms (the paper's figures and the goldens rest on them).
#include <gtest/gtest.h>

#include <cmath>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/attitude_jitter.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;

FlightSpec Orbit() {
  FlightSpec f;
  f.path = PathKind::kOrbit;
  f.altitude_m = 60.0;
  f.speed_mps = 12.0;
  f.orbit.radius_m = 80.0;
  f.orbit.turns = 1.0;
  return f;
}

// crab = asin(w_cross / v_air): the cross-track wind over the air speed,
// with the ground track and ground speed unchanged.
TEST(FlightAttitude, WindCrabsTheHeadingOffTheTrack) {
  FlightSpec f = Orbit();
  const Trajectory calm(f);
  f.wind = {3.0, -4.0};  // 5 m/s towards the north-west
  const Trajectory windy(f);
  const Eigen::Vector2d wind(3.0, -4.0);
  for (double t = 0.0; t <= windy.duration_s(); t += 2.9) {
    const TruthPose a = calm.At(t);
    const TruthPose b = windy.At(t);
    EXPECT_EQ(a.p_in_nav, b.p_in_nav);  // the ground track stays the path
    EXPECT_EQ(a.v_in_nav, b.v_in_nav);
    const Eigen::Vector2d v_ground = b.v_in_nav.head<2>();
    const Eigen::Vector2d track = v_ground.normalized();
    const Eigen::Vector2d right(-track.y(), track.x());
    const double w_cross = wind.dot(right);  // wind towards the right of the track
    const double v_air = (v_ground - wind).norm();
    const double crab = std::remainder(b.yaw_rad - a.yaw_rad, 2 * kPi);
    // Into the wind: a wind to the right turns the nose to the left.
    EXPECT_NEAR(crab, -std::asin(w_cross / v_air), 1e-12) << t;
  }
}

TEST(FlightAttitude, WindAtLeastTheGroundSpeedIsAnError) {
  FlightSpec f = Orbit();
  f.wind = {12.0, 0.0};
  EXPECT_NE(BuildFlightPath(f).problem.find("flight.wind (12 m/s) must be slower than the ground "
                                            "speed"),
            std::string::npos)
      << BuildFlightPath(f).problem;
}

JitterSpec Jitter(std::uint64_t seed) {
  JitterSpec j;
  j.sigma_deg = 0.5;
  j.bandwidth_hz = 2.0;
  j.seed = seed;
  return j;
}

TEST(AttitudeJitter, SameSeedSameBitsOtherSeedOtherValues) {
  const AttitudeJitter a(Jitter(7)), b(Jitter(7)), c(Jitter(8));
  for (double t : {0.0, 0.1, 3.7, 100.0}) {
    EXPECT_EQ(a.At(t), b.At(t));
    EXPECT_NE(a.At(t), c.At(t));
  }
  // The trajectory adds it to the level truth.
  FlightSpec f = Orbit();
  const TruthPose level = Trajectory(f).At(4.0);
  f.jitter = Jitter(7);
  const TruthPose shaken = Trajectory(f).At(4.0);
  const Eigen::Vector3d d = a.At(4.0);
  EXPECT_NEAR(std::remainder(shaken.yaw_rad - level.yaw_rad - d[0], 2 * kPi), 0.0, 1e-15);
  EXPECT_EQ(shaken.pitch_rad, d[1]);
  EXPECT_EQ(shaken.roll_rad, d[2]);
  EXPECT_EQ(shaken.p_in_nav, level.p_in_nav);
  EXPECT_EQ(AttitudeJitter(JitterSpec{}).At(4.0), Eigen::Vector3d::Zero());
}

// Over seeds, at fixed times, each axis has mean 0 and rms sigma_deg; over
// a long flight the time average is near 0 too.
TEST(AttitudeJitter, ZeroMeanAndSigmaRms) {
  const int seeds = 4000;
  const double sigma = geometry::DegToRad(0.5);
  for (double t : {0.0, 12.5}) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
    for (int s = 0; s < seeds; ++s) {
      const Eigen::Vector3d d = AttitudeJitter(Jitter(s)).At(t);
      sum += d;
      sum_sq += d.cwiseProduct(d);
    }
    for (int axis = 0; axis < 3; ++axis) {
      // 4 standard errors of the mean; the rms within 5 % (its standard
      // error is about sigma / sqrt(2 N) = 1.1 %, plus the tones' kurtosis).
      EXPECT_NEAR(sum[axis] / seeds, 0.0, 4.0 * sigma / std::sqrt(seeds)) << axis;
      EXPECT_NEAR(std::sqrt(sum_sq[axis] / seeds), sigma, 0.05 * sigma) << axis;
    }
  }
  const AttitudeJitter one(Jitter(3));
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 60000;
  for (int k = 0; k < n; ++k) mean += one.At(k * 0.01) / n;  // 600 s
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(std::abs(mean[axis]), 0.1 * sigma) << axis;
}

// The paper's line and arc: the closed forms they had before the path was
// split into segments, to the bit.
TEST(FlightAttitude, LineAndArcKeepTheirClosedFormsToTheBit) {
  FlightSpec line;
  line.path = PathKind::kLine;
  line.line = {-100.0, 7.0, 33.0, 115.0};
  const Trajectory l(line);
  for (double t : {0.0, 1.25, 17.0, 33.0}) {
    const double heading = geometry::DegToRad(33.0);
    const Eigen::Vector3d direction(std::cos(heading), std::sin(heading), 0.0);
    const Eigen::Vector3d start(-100.0, 7.0, -45.0);
    const TruthPose p = l.At(t);
    EXPECT_EQ(p.p_in_nav, start + 3.44 * t * direction);
    EXPECT_EQ(p.v_in_nav, 3.44 * direction);
    EXPECT_EQ(p.yaw_rad, geometry::WrapAngle(heading));
    EXPECT_EQ(p.pitch_rad, 0.0);
    EXPECT_EQ(p.roll_rad, 0.0);
  }
  FlightSpec arc;
  arc.path = PathKind::kArc;
  arc.arc.center_north_m = 10.0;
  arc.arc.center_east_m = -20.0;
  arc.arc.start_angle_deg = 270.0;
  arc.arc.direction = ArcDirection::kCounterClockwise;
  const Trajectory a(arc);
  EXPECT_EQ(a.duration_s(), 73.0 * geometry::DegToRad(270.0) / 3.44);
  for (double t : {0.0, 1.25, 17.0, 99.0}) {
    const double sense = -1.0;
    const double alpha = geometry::DegToRad(270.0) + sense * (3.44 / 73.0) * t;
    const double c = std::cos(alpha), s = std::sin(alpha);
    const TruthPose p = a.At(t);
    EXPECT_EQ(p.p_in_nav, Eigen::Vector3d(10.0 + 73.0 * c, -20.0 + 73.0 * s, -45.0));
    EXPECT_EQ(p.v_in_nav, sense * 3.44 * Eigen::Vector3d(-s, c, 0.0));
    EXPECT_EQ(p.yaw_rad, geometry::WrapAngle(alpha + sense * 0.5 * M_PI));
    EXPECT_EQ(p.roll_rad, 0.0);
  }
}

}  // namespace
}  // namespace geoloc::scenes
