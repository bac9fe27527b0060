#pragma once
// The ground track of every flight kind as one list of pieces: straight
// segments and circular arcs, each flown at a constant ground speed and a
// constant vertical speed (docs/scenario-format.md, `flight`). A line is one
// straight segment, an arc or an orbit one arc, a waypoint flight its legs
// with fillet arcs at the turns (waypoint_path.cpp). Trajectory (trajectory.h)
// samples it and puts the attitude on it.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

struct PathSegment {
  enum class Kind { kStraight, kArc };
  Kind kind = Kind::kStraight;
  double start_time_s = 0.0;    // seconds from the start of the flight
  double duration_s = 0.0;      // seconds, > 0
  double speed_mps = 0.0;       // horizontal ground speed, metres/second, > 0
  double start_down_m = 0.0;    // NED down at the segment's start, metres
  double climb_rate_mps = 0.0;  // vertical speed, up positive, metres/second
  // kStraight: start point and track direction.
  Eigen::Vector2d start_ne = Eigen::Vector2d::Zero();  // north, east metres
  double track_rad = 0.0;                              // radians clockwise from north
  // kArc: centre, radius, bearing of the UAV from the centre at the start,
  // and the sense: +1 clockwise seen from above (a right turn), -1 not.
  Eigen::Vector2d center_ne = Eigen::Vector2d::Zero();  // north, east metres
  double radius_m = 0.0;
  double start_angle_rad = 0.0;
  double sense = 1.0;

  double end_time_s() const { return start_time_s + duration_s; }
};

// Where a segment puts the UAV at a time, before any attitude is made.
struct PathSample {
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // NED metres
  Eigen::Vector3d v_in_nav = Eigen::Vector3d::Zero();  // NED metres/second
  double track_rad = 0.0;      // direction of the horizontal ground velocity, clockwise from north
  double turn_radius_m = 0.0;  // 0 on a straight segment
  double turn_sense = 0.0;     // +1 right turn, -1 left turn, 0 straight
};

// `time_s` is clamped to the segment.
PathSample SampleSegment(const PathSegment& segment, double time_s);

struct FlightPath {
  std::vector<PathSegment> segments;  // in time order, each starting where the last ended
  double duration_s() const { return segments.empty() ? 0.0 : segments.back().end_time_s(); }
  bool Climbs() const;  // a segment has a vertical speed
};

// The path of `flight`, or a message naming the field that makes it
// impossible (`problem` non-empty; `path` then empty). Field ranges are
// checked first (CheckFlight in scenario.cpp), so this sees finite values.
struct FlightPathOrProblem {
  FlightPath path;
  std::string problem;
};
FlightPathOrProblem BuildFlightPath(const FlightSpec& flight);

// The kinds' builders (one file each), called by BuildFlightPath.
FlightPathOrProblem BuildLinePath(const FlightSpec& flight);
FlightPathOrProblem BuildArcPath(const FlightSpec& flight);
FlightPathOrProblem BuildOrbitPath(const FlightSpec& flight);
// A level arc about (center_north_m, center_east_m) at flight.altitude_m and
// flight.speed_mps, starting at the bearing start_angle_deg from the centre:
// the one piece of `arc` and of `orbit`.
PathSegment LevelArcSegment(const FlightSpec& flight, double center_north_m, double center_east_m,
                            double radius_m, double start_angle_deg, ArcDirection direction,
                            double duration_s);
FlightPathOrProblem BuildWaypointPath(const FlightSpec& flight);

// r = v^2 / (g tan(phi)): the radius of a level coordinated turn at ground
// speed v and bank phi, metres.
double CoordinatedTurnRadius(double speed_mps, double bank_rad);

}  // namespace geoloc::scenes
