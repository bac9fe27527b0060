// Sampling of the flight path's pieces, and BuildFlightPath's dispatch to
// the builder of each path kind (docs/scenario-format.md, `flight`).
#include <algorithm>
#include <cmath>
#include <sstream>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/flight_path.h"
#include "geoloc/scenes/message_number.h"

namespace geoloc::scenes {
namespace {

std::string Num(double value) { return MessageNumber(value, 6); }

}  // namespace

PathSample SampleSegment(const PathSegment& segment, double time_s) {
  // tau is t itself on a path's first segment (start 0), so that a line and
  // an arc give the bits they gave before waypoint flights existed.
  const double tau =
      std::clamp(time_s, segment.start_time_s, segment.end_time_s()) - segment.start_time_s;
  const double speed = segment.speed_mps;
  PathSample out;
  if (segment.kind == PathSegment::Kind::kStraight) {
    const double heading = segment.track_rad;
    const Eigen::Vector3d direction(std::cos(heading), std::sin(heading), 0.0);
    const Eigen::Vector3d start(segment.start_ne.x(), segment.start_ne.y(), segment.start_down_m);
    out.p_in_nav = start + speed * tau * direction;
    out.v_in_nav = speed * direction;
    out.track_rad = geometry::WrapAngle(heading);
  } else {
    // The bearing of the UAV from the centre grows clockwise (seen from
    // above, north towards east) on a clockwise turn.
    const double sense = segment.sense;
    const double alpha = segment.start_angle_rad + sense * (speed / segment.radius_m) * tau;
    const double c = std::cos(alpha);
    const double s = std::sin(alpha);
    out.p_in_nav =
        Eigen::Vector3d(segment.center_ne.x() + segment.radius_m * c,
                        segment.center_ne.y() + segment.radius_m * s, segment.start_down_m);
    out.v_in_nav = sense * speed * Eigen::Vector3d(-s, c, 0.0);
    out.track_rad = geometry::WrapAngle(alpha + sense * 0.5 * M_PI);
    out.turn_radius_m = segment.radius_m;
    out.turn_sense = sense;
  }
  if (segment.climb_rate_mps != 0.0) {
    out.p_in_nav.z() = segment.start_down_m - segment.climb_rate_mps * tau;
    out.v_in_nav.z() = -segment.climb_rate_mps;
  }
  return out;
}

bool FlightPath::Climbs() const {
  return std::any_of(segments.begin(), segments.end(),
                     [](const PathSegment& s) { return s.climb_rate_mps != 0.0; });
}

double CoordinatedTurnRadius(double speed_mps, double bank_rad) {
  return speed_mps * speed_mps / (kGravityMps2 * std::tan(bank_rad));
}

FlightPathOrProblem BuildFlightPath(const FlightSpec& flight) {
  FlightPathOrProblem out;
  switch (flight.path) {
    case PathKind::kLine:
      out = BuildLinePath(flight);
      break;
    case PathKind::kArc:
      out = BuildArcPath(flight);
      break;
    case PathKind::kOrbit:
      out = BuildOrbitPath(flight);
      break;
    case PathKind::kWaypoints:
      out = BuildWaypointPath(flight);
      break;
  }
  if (!out.problem.empty()) return out;
  // The heading follows the air velocity v_ground - wind, which must never
  // vanish: the wind must be slower than the ground speed everywhere.
  const double wind_mps = std::hypot(flight.wind.north_mps, flight.wind.east_mps);
  for (const PathSegment& s : out.path.segments) {
    if (wind_mps > 0.0 && !(wind_mps < s.speed_mps)) {
      out.path.segments.clear();
      out.problem = "flight.wind (" + Num(wind_mps) +
                    " m/s) must be slower than the ground speed on every part of the path (" +
                    Num(s.speed_mps) + " m/s at t = " + Num(s.start_time_s) +
                    " s): the heading follows the air velocity, ground velocity - wind, which "
                    "would vanish; lower the wind or fly faster";
      return out;
    }
  }
  return out;
}

}  // namespace geoloc::scenes
