#include "geoloc/scenes/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geoloc/geometry/rotation.h"

namespace geoloc::scenes {
namespace {

FlightPath BuiltOrThrow(const FlightSpec& flight) {
  FlightPathOrProblem built = BuildFlightPath(flight);
  if (!built.problem.empty()) throw std::invalid_argument("Trajectory: " + built.problem);
  return std::move(built.path);
}

}  // namespace

Trajectory::Trajectory(const FlightSpec& flight)
    : flight_(flight), path_(BuiltOrThrow(flight)), jitter_(flight.jitter) {}

TruthPose Trajectory::At(double time_s) const {
  const double t = std::clamp(time_s, 0.0, duration_s());
  // The last segment that starts at or before t.
  const auto next =
      std::upper_bound(path_.segments.begin(), path_.segments.end(), t,
                       [](double time, const PathSegment& s) { return time < s.start_time_s; });
  const PathSegment& segment = next == path_.segments.begin() ? *next : *(next - 1);
  const PathSample sample = SampleSegment(segment, t);

  TruthPose pose;
  pose.time_s = t;
  pose.p_in_nav = sample.p_in_nav;
  pose.v_in_nav = sample.v_in_nav;
  pose.yaw_rad = sample.track_rad;
  pose.pitch_rad = 0.0;
  pose.roll_rad = 0.0;
  const Eigen::Vector2d v_ground = sample.v_in_nav.head<2>();
  const WindSpec& wind = flight_.wind;
  if (wind.north_mps != 0.0 || wind.east_mps != 0.0) {
    // The nose points along the air velocity; the ground track stays the
    // path, so the heading differs from it by the crab angle, whose sine
    // is the cross-track wind over the air speed.
    const Eigen::Vector2d v_air = v_ground - Eigen::Vector2d(wind.north_mps, wind.east_mps);
    pose.yaw_rad = std::atan2(v_air.y(), v_air.x());
  }
  if (segment.climb_rate_mps != 0.0) {
    // No angle of attack: the nose is along the flight-path angle.
    pose.pitch_rad = std::atan2(segment.climb_rate_mps, segment.speed_mps);
  }
  if (flight_.bank && sample.turn_radius_m > 0.0) {
    // The coordinated turn: lift tilted so that its horizontal part is the
    // centripetal force, tan(roll) = v^2 / (g r); right wing down turning right.
    pose.roll_rad = sample.turn_sense * std::atan(segment.speed_mps * segment.speed_mps /
                                                  (kGravityMps2 * sample.turn_radius_m));
  }
  if (jitter_.enabled()) {
    const Eigen::Vector3d d = jitter_.At(t);
    pose.yaw_rad = geometry::WrapAngle(pose.yaw_rad + d[0]);
    pose.pitch_rad += d[1];
    pose.roll_rad += d[2];
  }
  return pose;
}

}  // namespace geoloc::scenes
