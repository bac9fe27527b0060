// The reader of the scenario's `flight:` block (docs/scenario-format.md):
// which keys each path kind has, which go together, and the waypoints and
// orbit centres given as latitude/longitude, put into the local NED frame
// with GeographicLib's LocalCartesian about geodetic_origin (the same
// conversion scenes/geodetic.h makes back to WGS84). Value ranges are
// Scenario::Check's; what can be flown is BuildFlightPath's.
#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "geoloc/scenes/geodetic.h"
#include "scenario_blocks.h"

namespace geoloc::scenes {

// North and east of a latitude/longitude pair in the block, through the
// origin (geodetic.h); `lat_key`, `lon_key` name
// the keys, which must both be there and must not come with north/east.
void ReadGeodetic(const checked_yaml::Block& b, const std::string& lat_key,
                  const std::string& lon_key, const std::string& north_key,
                  const std::string& east_key, const GeodeticOrigin* origin, double* north_m,
                  double* east_m) {
  const bool lat = b.Has(lat_key);
  const bool lon = b.Has(lon_key);
  if (!lat && !lon) return;
  if (lat != lon) {
    const std::string& given = lat ? lat_key : lon_key;
    b.Fail(given, b.PathOf(given) + " needs " + b.PathOf(lat ? lon_key : lat_key) +
                      " too: a position is a latitude and a longitude");
  }
  for (const std::string& key : {north_key, east_key}) {
    if (b.Has(key)) {
      b.Fail(key, b.PathOf(key) + ": give the position either as " + north_key + "/" + east_key +
                      " or as " + lat_key + "/" + lon_key + ", not both");
    }
  }
  if (origin == nullptr) {
    b.Fail(lat_key, b.PathOf(lat_key) +
                        ": a latitude/longitude needs the scenario's geodetic_origin (the NED "
                        "origin it is measured from); add geodetic_origin: {latitude_deg, "
                        "longitude_deg, height_m} or give " +
                        north_key + "/" + east_key + " in metres");
  }
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  b.Double(lat_key, &latitude_deg);
  b.Double(lon_key, &longitude_deg);
  if (!(latitude_deg >= -90.0 && latitude_deg <= 90.0)) {
    b.Fail(lat_key, b.PathOf(lat_key) + " must be in [-90, 90] degrees");
  }
  if (!(longitude_deg >= -180.0 && longitude_deg <= 180.0)) {
    b.Fail(lon_key, b.PathOf(lon_key) + " must be in [-180, 180] degrees");
  }
  if (!(origin->latitude_deg >= -90.0 && origin->latitude_deg <= 90.0 &&
        origin->longitude_deg >= -180.0 && origin->longitude_deg <= 180.0 &&
        std::isfinite(origin->height_m))) {
    b.Fail(lat_key, b.PathOf(lat_key) + ": geodetic_origin is out of range (see its error)");
  }
  // The point at the origin's ellipsoidal height: the horizontal position
  // in the local plane; the altitude stays altitude_m above that plane.
  const Eigen::Vector3d p_in_nav =
      NedFromWgs84(*origin, Wgs84{latitude_deg, longitude_deg, origin->height_m});
  *north_m = p_in_nav.x();
  *east_m = p_in_nav.y();
}

namespace {

using checked_yaml::Block;
using checked_yaml::EnumValues;

const char* PathName(PathKind kind) {
  switch (kind) {
    case PathKind::kLine:
      return "line";
    case PathKind::kArc:
      return "arc";
    case PathKind::kWaypoints:
      return "waypoints";
    case PathKind::kOrbit:
      return "orbit";
  }
  return "";
}

const EnumValues<ArcDirection>& Directions() {
  static const EnumValues<ArcDirection> values = {
      {"clockwise", ArcDirection::kClockwise},
      {"counterclockwise", ArcDirection::kCounterClockwise}};
  return values;
}

void ReadWaypoints(const Block& w, const GeodeticOrigin* origin, WaypointPath* out) {
  w.Require("points");
  w.MaxItems("points", kMaxWaypoints);
  w.Double("max_climb_rate_mps", &out->max_climb_rate_mps);
  w.Double("max_flight_path_angle_deg", &out->max_flight_path_angle_deg);
  const std::vector<Block> items = w.Items(
      "points", {"north_m", "east_m", "latitude_deg", "longitude_deg", "altitude_m", "speed_mps"});
  if (items.size() < 2) {
    w.Fail("points", w.PathOf("points") + " has " + std::to_string(items.size()) +
                         " point(s); a waypoint flight needs at least 2");
  }
  out->points.clear();
  for (size_t i = 0; i < items.size(); ++i) {
    const Block& p = items[i];
    Waypoint point;
    if (!p.Has("north_m") && !p.Has("east_m") && !p.Has("latitude_deg") &&
        !p.Has("longitude_deg")) {
      p.Fail("north_m", "flight.waypoints.points[" + std::to_string(i) +
                            "] has no position: give north_m and east_m (NED metres) or "
                            "latitude_deg and longitude_deg");
    }
    p.Double("north_m", &point.north_m);
    p.Double("east_m", &point.east_m);
    ReadGeodetic(p, "latitude_deg", "longitude_deg", "north_m", "east_m", origin, &point.north_m,
                 &point.east_m);
    if (p.Has("altitude_m")) {
      double value = 0.0;
      p.Double("altitude_m", &value);
      point.altitude_m = value;
    }
    if (p.Has("speed_mps")) {
      if (i + 1 == items.size()) {
        p.Fail("speed_mps", p.PathOf("speed_mps") +
                                ": the last waypoint ends the flight and no leg starts there; "
                                "remove it (a point's speed_mps is that of the leg to the next)");
      }
      double value = 0.0;
      p.Double("speed_mps", &value);
      point.speed_mps = value;
    }
    out->points.push_back(point);
  }
}

void ReadOrbit(const Block& o, const GeodeticOrigin* origin, OrbitPath* out) {
  o.Double("center_north_m", &out->center_north_m);
  o.Double("center_east_m", &out->center_east_m);
  ReadGeodetic(o, "center_latitude_deg", "center_longitude_deg", "center_north_m", "center_east_m",
               origin, &out->center_north_m, &out->center_east_m);
  o.Double("radius_m", &out->radius_m);
  o.Double("start_angle_deg", &out->start_angle_deg);
  o.Enum<ArcDirection>("direction", Directions(), &out->direction);
  if (o.Has("turns") == o.Has("duration_s")) {
    o.Fail(o.Has("turns") ? "duration_s" : "turns",
           "flight.orbit: give exactly one of turns (full circles) and duration_s (seconds)" +
               std::string(o.Has("turns") ? ", not both" : ""));
  }
  o.Double("turns", &out->turns);
  o.Double("duration_s", &out->duration_s);
}

}  // namespace

const std::vector<std::string>& FlightKeys() {
  static const std::vector<std::string> keys = {"path", "altitude_m", "speed_mps", "line",
                                                "arc",  "waypoints",  "orbit",     "bank_limit_deg",
                                                "bank", "wind",       "jitter"};
  return keys;
}

void ReadFlightBlock(const Block& fl, const GeodeticOrigin* origin, FlightSpec* flight) {
  fl.Require("path");
  fl.Enum<PathKind>("path",
                    {{"line", PathKind::kLine},
                     {"arc", PathKind::kArc},
                     {"waypoints", PathKind::kWaypoints},
                     {"orbit", PathKind::kOrbit}},
                    &flight->path);
  fl.Double("altitude_m", &flight->altitude_m);
  fl.Double("speed_mps", &flight->speed_mps);
  fl.Double("bank_limit_deg", &flight->bank_limit_deg);
  fl.Bool("bank", &flight->bank);
  const std::string path = PathName(flight->path);
  for (const PathKind kind :
       {PathKind::kLine, PathKind::kArc, PathKind::kWaypoints, PathKind::kOrbit}) {
    const std::string name = PathName(kind);
    if (kind != flight->path && fl.Has(name)) {
      fl.Fail(name, "flight." + name + " is only allowed when flight.path is " + name + " (it is " +
                        path + "); remove it or set flight.path: " + name);
    }
  }
  fl.Require(path, " (flight.path is " + path + ")");
  switch (flight->path) {
    case PathKind::kLine: {
      const Block line =
          fl.Child("line", {"start_north_m", "start_east_m", "heading_deg", "length_m"});
      line.Double("start_north_m", &flight->line.start_north_m);
      line.Double("start_east_m", &flight->line.start_east_m);
      line.Double("heading_deg", &flight->line.heading_deg);
      line.Double("length_m", &flight->line.length_m);
      break;
    }
    case PathKind::kArc: {
      const Block arc = fl.Child("arc", {"center_north_m", "center_east_m", "radius_m",
                                         "start_angle_deg", "sweep_deg", "direction"});
      arc.Double("center_north_m", &flight->arc.center_north_m);
      arc.Double("center_east_m", &flight->arc.center_east_m);
      arc.Double("radius_m", &flight->arc.radius_m);
      arc.Double("start_angle_deg", &flight->arc.start_angle_deg);
      arc.Double("sweep_deg", &flight->arc.sweep_deg);
      arc.Enum<ArcDirection>("direction", Directions(), &flight->arc.direction);
      break;
    }
    case PathKind::kWaypoints:
      ReadWaypoints(
          fl.Child("waypoints", {"points", "max_climb_rate_mps", "max_flight_path_angle_deg"}),
          origin, &flight->waypoints);
      break;
    case PathKind::kOrbit:
      ReadOrbit(fl.Child("orbit", {"center_north_m", "center_east_m", "center_latitude_deg",
                                   "center_longitude_deg", "radius_m", "start_angle_deg",
                                   "direction", "turns", "duration_s"}),
                origin, &flight->orbit);
      break;
  }
  if (fl.Has("wind")) {
    const Block w = fl.Child("wind", {"north_mps", "east_mps"});
    w.Double("north_mps", &flight->wind.north_mps);
    w.Double("east_mps", &flight->wind.east_mps);
  }
  if (fl.Has("jitter")) {
    const Block j = fl.Child("jitter", {"sigma_deg", "bandwidth_hz", "seed"});
    j.Double("sigma_deg", &flight->jitter.sigma_deg);
    j.Double("bandwidth_hz", &flight->jitter.bandwidth_hz);
    j.UInt64("seed", &flight->jitter.seed);
  }
}

}  // namespace geoloc::scenes
