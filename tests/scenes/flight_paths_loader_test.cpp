// The `flight:` keys of the waypoint and orbit paths, wind, bank and
// jitter, as read from YAML: values, latitude/longitude through the
// origin, and the errors that name the field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/trajectory.h"
#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

using test::Edited;
using test::ErrorOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const char* const kLineBlock = "  path: line\n  line:\n    length_m: 100\n";

std::string WithFlight(const std::string& flight, const std::string& maneuver = "loiter") {
  std::string text = Edited(kLineBlock, flight);
  text.replace(text.find("overflight"), 10, maneuver);
  return text;
}

const char* const kWaypoints =
    "  path: waypoints\n"
    "  speed_mps: 10\n"
    "  bank_limit_deg: 30\n"
    "  bank: true\n"
    "  waypoints:\n"
    "    max_climb_rate_mps: 3\n"
    "    points:\n"
    "      - {north_m: 0, east_m: 0, altitude_m: 40}\n"
    "      - {north_m: 100, east_m: 0, speed_mps: 8}\n"
    "      - {north_m: 100, east_m: 100, altitude_m: 45}\n";

TEST(FlightPathsLoader, ReadsWaypoints) {
  const Scenario s = LoadScenarioFromString(WithFlight(kWaypoints), "x.yaml");
  EXPECT_EQ(s.flight.path, PathKind::kWaypoints);
  ASSERT_EQ(s.flight.waypoints.points.size(), 3u);
  EXPECT_EQ(s.flight.waypoints.points[1].north_m, 100.0);
  EXPECT_EQ(s.flight.waypoints.points[0].altitude_m, 40.0);
  EXPECT_FALSE(s.flight.waypoints.points[1].altitude_m.has_value());
  EXPECT_EQ(s.flight.waypoints.points[1].speed_mps, 8.0);
  EXPECT_EQ(s.flight.waypoints.max_climb_rate_mps, 3.0);
  EXPECT_TRUE(s.flight.bank);
  // Point 1 takes flight.altitude_m (45): the first leg climbs 5 m.
  const Trajectory t(s.flight);
  EXPECT_TRUE(t.path().Climbs());
  EXPECT_NEAR(t.At(t.duration_s()).p_in_nav.z(), -45.0, 1e-9);
}

TEST(FlightPathsLoader, LatitudeLongitudeWaypointsGoThroughTheOrigin) {
  std::string text = WithFlight(
      "  path: waypoints\n"
      "  waypoints:\n"
      "    points:\n"
      "      - {latitude_deg: 1.2966, longitude_deg: 103.7764}\n"
      "      - {latitude_deg: 1.2975, longitude_deg: 103.7764}\n"
      "      - {latitude_deg: 1.2975, longitude_deg: 103.7773}\n");
  text += "geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10}\n";
  const Scenario s = LoadScenarioFromString(text, "x.yaml");
  const auto& p = s.flight.waypoints.points;
  EXPECT_NEAR(p[0].north_m, 0.0, 1e-9);
  EXPECT_NEAR(p[0].east_m, 0.0, 1e-9);
  // Independent truth: the geodesic distances on the ellipsoid along the
  // meridian and the parallel (the local plane differs by well under 1 mm
  // over 100 m).
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  double north = 0.0, east = 0.0;
  g.Inverse(1.2966, 103.7764, 1.2975, 103.7764, north);
  g.Inverse(1.2975, 103.7764, 1.2975, 103.7773, east);
  EXPECT_NEAR(p[1].north_m, north, 1e-3);
  EXPECT_NEAR(p[1].east_m, 0.0, 1e-9);
  EXPECT_NEAR(p[2].east_m, east, 1e-3);
  EXPECT_NEAR(north, 99.5, 0.5);  // 0.0009 deg of latitude
}

TEST(FlightPathsLoader, ReadsOrbitWindAndJitter) {
  const Scenario s = LoadScenarioFromString(
      WithFlight("  path: orbit\n"
                 "  orbit: {center_north_m: 5, center_east_m: -3, radius_m: 60, start_angle_deg: "
                 "180, direction: counterclockwise, turns: 2}\n"
                 "  wind: {north_mps: 1.5, east_mps: -2}\n"
                 "  jitter: {sigma_deg: 0.3, bandwidth_hz: 1.5, seed: 9}\n"),
      "x.yaml");
  EXPECT_EQ(s.flight.path, PathKind::kOrbit);
  EXPECT_EQ(s.flight.orbit.center_north_m, 5.0);
  EXPECT_EQ(s.flight.orbit.radius_m, 60.0);
  EXPECT_EQ(s.flight.orbit.direction, ArcDirection::kCounterClockwise);
  EXPECT_EQ(s.flight.orbit.turns, 2.0);
  EXPECT_EQ(s.flight.wind.east_mps, -2.0);
  EXPECT_EQ(s.flight.jitter.sigma_deg, 0.3);
  EXPECT_EQ(s.flight.jitter.bandwidth_hz, 1.5);
  EXPECT_EQ(s.flight.jitter.seed, 9u);
}

TEST(FlightPathsLoader, BadInputNamesTheField) {
  // Fewer than 2 waypoints.
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {north_m: 0}\n")),
              StartsWith("x.yaml:10: flight.waypoints.points has 1 point(s); a waypoint flight "
                         "needs at least 2"));
  // Zero speed on a leg.
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {north_m: 0, speed_mps: 0}\n      - {north_m: 50}\n")),
              HasSubstr("flight.waypoints.points[0].speed_mps must be in (0, 300] m/s (got 0)"));
  // Bank limit out of (0, 60].
  for (const char* bank : {"0", "61", "-5"}) {
    EXPECT_THAT(ErrorOf(WithFlight(kWaypoints), {std::string("flight.bank_limit_deg=") + bank}),
                HasSubstr("flight.bank_limit_deg must be in (0, 60] degrees"))
        << bank;
  }
  // A turn that cannot be flown between two close waypoints.
  EXPECT_THAT(
      ErrorOf(WithFlight(kWaypoints),
              {"flight.waypoints.points[1].north_m=3", "flight.waypoints.points[0].altitude_m=45"}),
      HasSubstr("flight.waypoints.points[0] to flight.waypoints.points[1]: the leg is 3 m"));
  EXPECT_THAT(ErrorOf(WithFlight(kWaypoints), {"flight.waypoints.points[1].north_m=3",
                                               "flight.waypoints.points[0].altitude_m=45"}),
              HasSubstr("too short for the turns at its ends"));
  // Latitude/longitude without an origin, and half of a position.
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {latitude_deg: 1, longitude_deg: 2}\n"
                                 "      - {north_m: 50}\n")),
              StartsWith("x.yaml:11: flight.waypoints.points[0].latitude_deg: a "
                         "latitude/longitude needs the scenario's geodetic_origin"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {latitude_deg: 1}\n      - {north_m: 50}\n")),
              HasSubstr("flight.waypoints.points[0].latitude_deg needs "
                        "flight.waypoints.points[0].longitude_deg too"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {latitude_deg: 1, longitude_deg: 2, north_m: 3}\n"
                                 "      - {north_m: 50}\n")),
              HasSubstr("not both"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {altitude_m: 30}\n      - {north_m: 50}\n")),
              HasSubstr("flight.waypoints.points[0] has no position"));
  // The last waypoint's speed has no leg.
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {north_m: 0}\n      - {north_m: 50, speed_mps: 4}\n")),
              HasSubstr("flight.waypoints.points[1].speed_mps: the last waypoint ends the flight"));
  // Unknown keys and misplaced blocks.
  EXPECT_THAT(ErrorOf(WithFlight("  path: waypoints\n  waypoints:\n    points:\n"
                                 "      - {north_m: 0, alt_m: 3}\n      - {north_m: 50}\n")),
              HasSubstr("unknown key 'alt_m' in 'flight.waypoints.points[0]'"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: orbit\n  line: {length_m: 5}\n")),
              HasSubstr("flight.line is only allowed when flight.path is line (it is orbit)"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: orbit\n  orbit: {radius_m: 50}\n")),
              HasSubstr("flight.orbit: give exactly one of turns (full circles) and duration_s"));
  EXPECT_THAT(
      ErrorOf(WithFlight("  path: orbit\n  orbit: {radius_m: 50, turns: 1, duration_s: 9}\n")),
      HasSubstr("not both"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: orbit\n  orbit: {radius_m: 1, turns: 1}\n")),
              HasSubstr("flight.orbit.radius_m (1 m) is tighter than"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: orbit\n  orbit: {radius_m: 50, turns: 1}\n"
                                 "  jitter: {sigma_deg: -1}\n")),
              HasSubstr("flight.jitter.sigma_deg must be in [0, 10]"));
  EXPECT_THAT(ErrorOf(WithFlight("  path: orbit\n  orbit: {radius_m: 50, turns: 1}\n"
                                 "  wind: {north_mps: 4}\n")),
              HasSubstr("flight.wind (4 m/s) must be slower than the ground speed"));
}

// Every list size read from input is bounded before use.
TEST(FlightPathsLoader, WaypointListIsBounded) {
  std::string flight = "  path: waypoints\n  waypoints:\n    points:\n";
  for (int i = 0; i <= 1000; ++i) flight += "      - {north_m: " + std::to_string(i) + "}\n";
  EXPECT_THAT(ErrorOf(WithFlight(flight)),
              HasSubstr("flight.waypoints.points: 1001 items, over the limit of 1000"));
}

// Eq (11) needs a level flight; the loiter's triangulation takes a climb.
TEST(FlightPathsLoader, OverflightRefusesAClimb) {
  EXPECT_THAT(ErrorOf(WithFlight(kWaypoints, "overflight")),
              HasSubstr("maneuver: overflight needs a level flight"));
  EXPECT_EQ(
      ErrorOf(WithFlight(kWaypoints, "overflight"), {"flight.waypoints.points[0].altitude_m=45"}),
      "");
  EXPECT_EQ(ErrorOf(WithFlight(kWaypoints, "loiter")), "");
}

// Every `flight:` example of docs/scenario-format.md loads and flies.
TEST(FlightPathsLoader, TheFormatDocsFlightExamplesLoad) {
  std::ifstream in(std::string(GEOLOC_SOURCE_DIR) + "/docs/scenario-format.md");
  ASSERT_TRUE(in.good());
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  int examples = 0;
  for (size_t at = text.find("```yaml\nflight"); at != std::string::npos;
       at = text.find("```yaml\nflight", at + 1)) {
    const size_t begin = at + 8;
    const std::string block = text.substr(begin, text.find("```", begin) - begin);
    const std::string scenario =
        "maneuver: loiter\n"
        "geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10}\n"
        "camera: {mount: side, width_px: 640, height_px: 480, fov_deg: 60}\n"
        "goi: {}\n"
        "target: {shot_time_s: 0}\n" +
        block;
    try {
      const Scenario s = LoadScenarioFromString(scenario, "docs/scenario-format.md");
      EXPECT_GT(Trajectory(s.flight).duration_s(), 0.0) << block;
    } catch (const ScenarioError& e) {
      ADD_FAILURE() << e.what() << "\n" << block;
    }
    ++examples;
  }
  EXPECT_EQ(examples, 4);  // line, arc, waypoints, orbit
}

}  // namespace
}  // namespace geoloc::scenes
