// `path: waypoints`: straight legs between the waypoints, each turn at an
// interior waypoint flown as a fillet arc tangent to both legs.
//
// A level coordinated turn at ground speed v and bank phi has radius
// r = v^2 / (g tan phi); every fillet is flown at the bank limit
// (flight.bank_limit_deg) and the incoming leg's speed, so it is the
// tightest turn the UAV may fly, and it cuts the corner by
// r tan(|delta| / 2) along each leg for a heading change delta. The fillet
// is level at its waypoint's altitude; a leg climbs or descends at a
// constant rate over its straight part, from the altitude of its first
// waypoint to that of its second, within flight.waypoints'
// max_climb_rate_mps and max_flight_path_angle_deg. The speed changes to
// the next leg's where a fillet ends. Position and heading are continuous
// at every join (tests/scenes/waypoint_path_test.cpp).
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/flight_path.h"
#include "geoloc/scenes/message_number.h"

namespace geoloc::scenes {
namespace {

std::string Num(double value) { return MessageNumber(value, 6); }

std::string Point(size_t i) { return "flight.waypoints.points[" + std::to_string(i) + "]"; }

// A turn closer to a reversal than this cannot be filleted (its tangent
// distance r tan(|delta| / 2) grows without bound).
constexpr double kMaxTurnRad = M_PI - 1e-6;
constexpr double kMinTurnRad = 1e-9;  // below: the legs are collinear, no fillet

// The geometry of a waypoint flight: per point its north-east position and
// altitude; per leg i (point i to point i + 1) its speed (the one given at
// point i), length, unit direction and track; per interior point j its turn
// delta (positive clockwise, a right turn), fillet radius and the cut, the
// tangent distance r tan(|delta| / 2) along each leg (0 where the legs are
// collinear).
struct Legs {
  std::vector<Eigen::Vector2d> p;
  std::vector<double> altitude_m;
  std::vector<double> speed, length, track;
  std::vector<Eigen::Vector2d> unit;
  std::vector<double> delta, radius, cut;
};

// Fills `g` from flight.waypoints (at least 2 points); "" or the problem:
// two points at one place, a turn that reverses the track.
std::string LegGeometry(const FlightSpec& flight, Legs& g) {
  const std::vector<Waypoint>& w = flight.waypoints.points;
  const size_t n = w.size();
  const double bank_rad = geometry::DegToRad(flight.bank_limit_deg);
  std::vector<Eigen::Vector2d>& p = g.p;
  std::vector<double>& altitude_m = g.altitude_m;
  p.resize(n);
  altitude_m.resize(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = {w[i].north_m, w[i].east_m};
    altitude_m[i] = w[i].altitude_m.value_or(flight.altitude_m);
  }
  // Leg i runs from point i to point i + 1 at the speed given at point i.
  const size_t legs = n - 1;
  std::vector<double>& speed = g.speed;
  std::vector<double>& length = g.length;
  std::vector<double>& track = g.track;
  std::vector<Eigen::Vector2d>& unit = g.unit;
  speed.resize(legs);
  length.resize(legs);
  track.resize(legs);
  unit.resize(legs);
  for (size_t i = 0; i < legs; ++i) {
    speed[i] = w[i].speed_mps.value_or(flight.speed_mps);
    const Eigen::Vector2d d = p[i + 1] - p[i];
    length[i] = d.norm();
    if (!(length[i] > 1e-6)) {
      return Point(i) + " and " + Point(i + 1) + " are at the same place (" + Num(length[i]) +
             " m apart); remove one of them";
    }
    unit[i] = d / length[i];
    track[i] = std::atan2(unit[i].y(), unit[i].x());
  }
  // The turn at each interior point j: heading change delta (positive
  // clockwise, a right turn), radius and tangent distance along each leg.
  std::vector<double>& delta = g.delta;
  std::vector<double>& radius = g.radius;
  std::vector<double>& cut = g.cut;
  delta.assign(n, 0.0);
  radius.assign(n, 0.0);
  cut.assign(n, 0.0);
  for (size_t j = 1; j + 1 < n; ++j) {
    delta[j] = geometry::WrapAngle(track[j] - track[j - 1]);
    if (std::abs(delta[j]) > kMaxTurnRad) {
      return Point(j) + ": the track reverses there (a turn of " +
             Num(geometry::RadToDeg(delta[j])) +
             " deg), which no fillet of finite radius flies; add a waypoint to one side to "
             "turn in two steps";
    }
    if (std::abs(delta[j]) < kMinTurnRad) continue;
    radius[j] = CoordinatedTurnRadius(speed[j - 1], bank_rad);
    cut[j] = radius[j] * std::tan(0.5 * std::abs(delta[j]));
  }
  return "";
}

// Leg i's straight part of `straight_m`, checked: long enough for the turns
// at both its ends, and its climb (from point i's altitude to point
// i + 1's) within flight.waypoints' flight-path angle and climb rate. Sets
// *climb_rate_mps (0 for a level leg); "" or the problem.
std::string CheckLeg(const FlightSpec& flight, const Legs& g, size_t i, double straight_m,
                     double* climb_rate_mps) {
  const WaypointPath& spec = flight.waypoints;
  const std::vector<double>& altitude_m = g.altitude_m;
  const std::vector<double>& speed = g.speed;
  const std::vector<double>& length = g.length;
  const std::vector<double>& delta = g.delta;
  const std::vector<double>& radius = g.radius;
  const std::vector<double>& cut = g.cut;
  if (straight_m < -1e-9) {
    std::string why;
    for (size_t j : {i, i + 1}) {
      if (cut[j] == 0.0) continue;
      why += (why.empty() ? "" : ", ") + Point(j) + " turns " + Num(geometry::RadToDeg(delta[j])) +
             " deg on a radius of " + Num(radius[j]) + " m and needs " + Num(cut[j]) + " m";
    }
    return Point(i) + " to " + Point(i + 1) + ": the leg is " + Num(length[i]) +
           " m long, too short for the turns at its ends (" + why +
           "; the radius is v^2 / (g tan(flight.bank_limit_deg " + Num(flight.bank_limit_deg) +
           "))); move the waypoints apart, fly slower or raise flight.bank_limit_deg";
  }
  const double climb_m = altitude_m[i + 1] - altitude_m[i];
  if (climb_m != 0.0) {
    if (!(straight_m > 1e-6)) {
      return Point(i) + " to " + Point(i + 1) + ": the leg changes altitude by " + Num(climb_m) +
             " m but the turns at its ends leave no straight part to climb on; move the "
             "waypoints apart";
    }
    const double angle_deg = geometry::RadToDeg(std::atan(std::abs(climb_m) / straight_m));
    *climb_rate_mps = climb_m * speed[i] / straight_m;
    if (angle_deg > spec.max_flight_path_angle_deg) {
      return Point(i) + " to " + Point(i + 1) + ": changing altitude by " + Num(climb_m) +
             " m over the leg's " + Num(straight_m) +
             " m straight part is a flight-path angle of " + Num(angle_deg) +
             " deg, over flight.waypoints.max_flight_path_angle_deg " +
             Num(spec.max_flight_path_angle_deg) +
             "; move the waypoints apart or change altitude less";
    }
    if (std::abs(*climb_rate_mps) > spec.max_climb_rate_mps) {
      return Point(i) + " to " + Point(i + 1) + ": changing altitude by " + Num(climb_m) +
             " m over the leg's " + Num(straight_m) + " m straight part at " + Num(speed[i]) +
             " m/s needs " + Num(std::abs(*climb_rate_mps)) +
             " m/s vertical speed, over flight.waypoints.max_climb_rate_mps " +
             Num(spec.max_climb_rate_mps) +
             "; move the waypoints apart, fly slower or change altitude less";
    }
  }
  return "";
}

// Appends leg i's straight part (when it has one) and the fillet at its end
// (when it turns there) to `path`, starting at *time_s and advancing it.
void AppendLeg(const Legs& g, size_t i, double straight_m, double climb_rate_mps, double* time_s,
               FlightPath& path) {
  const std::vector<Eigen::Vector2d>& p = g.p;
  const std::vector<double>& altitude_m = g.altitude_m;
  const std::vector<double>& speed = g.speed;
  const std::vector<double>& track = g.track;
  const std::vector<Eigen::Vector2d>& unit = g.unit;
  const std::vector<double>& delta = g.delta;
  const std::vector<double>& radius = g.radius;
  const std::vector<double>& cut = g.cut;
  if (straight_m > 0.0) {
    PathSegment s;
    s.kind = PathSegment::Kind::kStraight;
    s.start_time_s = *time_s;
    s.speed_mps = speed[i];
    s.duration_s = straight_m / speed[i];
    s.start_down_m = -altitude_m[i];
    s.climb_rate_mps = climb_rate_mps;
    s.start_ne = p[i] + cut[i] * unit[i];
    s.track_rad = track[i];
    path.segments.push_back(s);
    *time_s += s.duration_s;
  }
  const size_t j = i + 1;
  if (cut[j] > 0.0) {
    // The fillet starts cut[j] before point j, its centre one radius to
    // the side the UAV turns to (right of the track for a right turn).
    PathSegment s;
    s.kind = PathSegment::Kind::kArc;
    s.start_time_s = *time_s;
    s.speed_mps = speed[i];
    s.sense = delta[j] > 0.0 ? 1.0 : -1.0;
    s.radius_m = radius[j];
    s.duration_s = radius[j] * std::abs(delta[j]) / speed[i];
    s.start_down_m = -altitude_m[j];
    const Eigen::Vector2d start = p[j] - cut[j] * unit[i];
    const Eigen::Vector2d right(-unit[i].y(), unit[i].x());
    s.center_ne = start + s.sense * radius[j] * right;
    const Eigen::Vector2d from_center = start - s.center_ne;
    s.start_angle_rad = std::atan2(from_center.y(), from_center.x());
    path.segments.push_back(s);
    *time_s += s.duration_s;
  }
}

}  // namespace

FlightPathOrProblem BuildWaypointPath(const FlightSpec& flight) {
  const std::vector<Waypoint>& w = flight.waypoints.points;
  FlightPathOrProblem out;
  const auto fail = [&out](const std::string& message) {
    out.path.segments.clear();
    out.problem = message;
    return out;
  };
  const size_t n = w.size();
  if (n < 2) {
    return fail("flight.waypoints.points has " + std::to_string(n) +
                " point(s); a waypoint flight needs at least 2");
  }
  Legs g;
  if (const std::string problem = LegGeometry(flight, g); !problem.empty()) return fail(problem);
  const size_t legs = n - 1;
  double time_s = 0.0;
  for (size_t i = 0; i < legs; ++i) {
    const double straight_m = g.length[i] - g.cut[i] - g.cut[i + 1];
    double climb_rate_mps = 0.0;
    if (const std::string problem = CheckLeg(flight, g, i, straight_m, &climb_rate_mps);
        !problem.empty()) {
      return fail(problem);
    }
    AppendLeg(g, i, straight_m, climb_rate_mps, &time_s, out.path);
  }
  return out;
}

}  // namespace geoloc::scenes
