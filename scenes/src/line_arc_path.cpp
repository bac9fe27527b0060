// The paper's two flights, each one piece of the flight path: the
// overflight's straight line and the loiter's circular arc, level at
// flight.altitude_m and flight.speed_mps (Sec. IV; scenes/paper/*.yaml).
#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/flight_path.h"

namespace geoloc::scenes {

FlightPathOrProblem BuildLinePath(const FlightSpec& flight) {
  PathSegment s;
  s.kind = PathSegment::Kind::kStraight;
  s.speed_mps = flight.speed_mps;
  s.start_down_m = -flight.altitude_m;
  s.start_ne = {flight.line.start_north_m, flight.line.start_east_m};
  s.track_rad = geometry::DegToRad(flight.line.heading_deg);
  s.duration_s = flight.line.length_m / flight.speed_mps;
  FlightPathOrProblem out;
  out.path.segments.push_back(s);
  return out;
}

PathSegment LevelArcSegment(const FlightSpec& flight, double center_north_m, double center_east_m,
                            double radius_m, double start_angle_deg, ArcDirection direction,
                            double duration_s) {
  PathSegment s;
  s.kind = PathSegment::Kind::kArc;
  s.speed_mps = flight.speed_mps;
  s.start_down_m = -flight.altitude_m;
  s.center_ne = {center_north_m, center_east_m};
  s.radius_m = radius_m;
  s.start_angle_rad = geometry::DegToRad(start_angle_deg);
  s.sense = direction == ArcDirection::kClockwise ? 1.0 : -1.0;
  s.duration_s = duration_s;
  return s;
}

FlightPathOrProblem BuildArcPath(const FlightSpec& flight) {
  const ArcPath& arc = flight.arc;
  FlightPathOrProblem out;
  out.path.segments.push_back(LevelArcSegment(
      flight, arc.center_north_m, arc.center_east_m, arc.radius_m, arc.start_angle_deg,
      arc.direction, arc.radius_m * geometry::DegToRad(arc.sweep_deg) / flight.speed_mps));
  return out;
}

}  // namespace geoloc::scenes
