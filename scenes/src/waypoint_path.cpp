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

}  // namespace

FlightPathOrProblem BuildWaypointPath(const FlightSpec& flight) {
  const WaypointPath& spec = flight.waypoints;
  const std::vector<Waypoint>& w = spec.points;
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
  const double bank_rad = geometry::DegToRad(flight.bank_limit_deg);
  std::vector<Eigen::Vector2d> p(n);
  std::vector<double> altitude_m(n);
  for (size_t i = 0; i < n; ++i) {
    p[i] = {w[i].north_m, w[i].east_m};
    altitude_m[i] = w[i].altitude_m.value_or(flight.altitude_m);
  }
  // Leg i runs from point i to point i + 1 at the speed given at point i.
  const size_t legs = n - 1;
  std::vector<double> speed(legs), length(legs), track(legs);
  std::vector<Eigen::Vector2d> unit(legs);
  for (size_t i = 0; i < legs; ++i) {
    speed[i] = w[i].speed_mps.value_or(flight.speed_mps);
    const Eigen::Vector2d d = p[i + 1] - p[i];
    length[i] = d.norm();
    if (!(length[i] > 1e-6)) {
      return fail(Point(i) + " and " + Point(i + 1) + " are at the same place (" + Num(length[i]) +
                  " m apart); remove one of them");
    }
    unit[i] = d / length[i];
    track[i] = std::atan2(unit[i].y(), unit[i].x());
  }
  // The turn at each interior point j: heading change delta (positive
  // clockwise, a right turn), radius and tangent distance along each leg.
  std::vector<double> delta(n, 0.0), radius(n, 0.0), cut(n, 0.0);
  for (size_t j = 1; j + 1 < n; ++j) {
    delta[j] = geometry::WrapAngle(track[j] - track[j - 1]);
    if (std::abs(delta[j]) > kMaxTurnRad) {
      return fail(Point(j) + ": the track reverses there (a turn of " +
                  Num(geometry::RadToDeg(delta[j])) +
                  " deg), which no fillet of finite radius flies; add a waypoint to one side to "
                  "turn in two steps");
    }
    if (std::abs(delta[j]) < kMinTurnRad) continue;
    radius[j] = CoordinatedTurnRadius(speed[j - 1], bank_rad);
    cut[j] = radius[j] * std::tan(0.5 * std::abs(delta[j]));
  }
  double time_s = 0.0;
  for (size_t i = 0; i < legs; ++i) {
    const double straight_m = length[i] - cut[i] - cut[i + 1];
    if (straight_m < -1e-9) {
      std::string why;
      for (size_t j : {i, i + 1}) {
        if (cut[j] == 0.0) continue;
        why += (why.empty() ? "" : ", ") + Point(j) + " turns " +
               Num(geometry::RadToDeg(delta[j])) + " deg on a radius of " + Num(radius[j]) +
               " m and needs " + Num(cut[j]) + " m";
      }
      return fail(Point(i) + " to " + Point(i + 1) + ": the leg is " + Num(length[i]) +
                  " m long, too short for the turns at its ends (" + why +
                  "; the radius is v^2 / (g tan(flight.bank_limit_deg " +
                  Num(flight.bank_limit_deg) +
                  "))); move the waypoints apart, fly slower or raise flight.bank_limit_deg");
    }
    const double climb_m = altitude_m[i + 1] - altitude_m[i];
    double climb_rate_mps = 0.0;
    if (climb_m != 0.0) {
      if (!(straight_m > 1e-6)) {
        return fail(Point(i) + " to " + Point(i + 1) + ": the leg changes altitude by " +
                    Num(climb_m) +
                    " m but the turns at its ends leave no straight part to climb on; move the "
                    "waypoints apart");
      }
      const double angle_deg = geometry::RadToDeg(std::atan(std::abs(climb_m) / straight_m));
      climb_rate_mps = climb_m * speed[i] / straight_m;
      if (angle_deg > spec.max_flight_path_angle_deg) {
        return fail(Point(i) + " to " + Point(i + 1) + ": changing altitude by " + Num(climb_m) +
                    " m over the leg's " + Num(straight_m) +
                    " m straight part is a flight-path angle of " + Num(angle_deg) +
                    " deg, over flight.waypoints.max_flight_path_angle_deg " +
                    Num(spec.max_flight_path_angle_deg) +
                    "; move the waypoints apart or change altitude less");
      }
      if (std::abs(climb_rate_mps) > spec.max_climb_rate_mps) {
        return fail(Point(i) + " to " + Point(i + 1) + ": changing altitude by " + Num(climb_m) +
                    " m over the leg's " + Num(straight_m) + " m straight part at " +
                    Num(speed[i]) + " m/s needs " + Num(std::abs(climb_rate_mps)) +
                    " m/s vertical speed, over flight.waypoints.max_climb_rate_mps " +
                    Num(spec.max_climb_rate_mps) +
                    "; move the waypoints apart, fly slower or change altitude less");
      }
    }
    if (straight_m > 0.0) {
      PathSegment s;
      s.kind = PathSegment::Kind::kStraight;
      s.start_time_s = time_s;
      s.speed_mps = speed[i];
      s.duration_s = straight_m / speed[i];
      s.start_down_m = -altitude_m[i];
      s.climb_rate_mps = climb_rate_mps;
      s.start_ne = p[i] + cut[i] * unit[i];
      s.track_rad = track[i];
      out.path.segments.push_back(s);
      time_s += s.duration_s;
    }
    const size_t j = i + 1;
    if (cut[j] > 0.0) {
      // The fillet starts cut[j] before point j, its centre one radius to
      // the side the UAV turns to (right of the track for a right turn).
      PathSegment s;
      s.kind = PathSegment::Kind::kArc;
      s.start_time_s = time_s;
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
      out.path.segments.push_back(s);
      time_s += s.duration_s;
    }
  }
  return out;
}

}  // namespace geoloc::scenes
