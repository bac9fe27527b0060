// Several and moving targets (docs/scenario-format.md, "target" and
// "targets"): a track's position against its closed form, the loader's and
// Scenario::Check's refusals with the key and the fix, and the printer's
// round trip.
#include <gtest/gtest.h>

#include <string>

#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/scenario_printer.h"

namespace geoloc::scenes {
namespace {

// A 115 m overflight at 3.44 m/s (33.4 s) with a moving primary, a static
// secondary and a moving decoy, in the synthetic mode (no world).
const std::string kBase = R"(
maneuver: overflight
camera: {mount: forward, depression_deg: 45, width_px: 640, height_px: 480, fov_deg: 30}
flight: {path: line, altitude_m: 45, speed_mps: 3.44,
         line: {start_north_m: -100, length_m: 115}}
goi: {}
target:
  name: truck
  track: {speed_mps: 0.5, start_time_s: 4, points: [{north_m: 50, east_m: 0}, {north_m: 50, east_m: 3}, {north_m: 54, east_m: 3}]}
  shot_time_s: 31.98
targets:
  - {name: shed, north_m: 40, east_m: -6, down_m: -1, shot_time_s: 25}
  - name: van
    role: decoy
    track: {speed_mps: 2, points: [{north_m: 30, east_m: 8}, {north_m: 30, east_m: -8}]}
)";

std::string LoadError(const std::string& yaml) {
  try {
    LoadScenarioFromString(yaml, "t.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(TargetTrack, PositionIsPiecewiseLinearInTimeAtTheTrackSpeed) {
  const Scenario s = LoadScenarioFromString(kBase, "t.yaml");
  ASSERT_EQ(s.other_targets.size(), 2u);
  const TargetSpec& t = s.target;
  ASSERT_TRUE(t.moves());
  EXPECT_EQ(t.role, TargetRole::kPrimary);
  EXPECT_EQ(t.p_in_nav, Eigen::Vector3d(50, 0, 0));  // the track's first point
  // Waits at the first point until start_time_s = 4 s.
  EXPECT_EQ(t.PositionAt(0.0), Eigen::Vector3d(50, 0, 0));
  EXPECT_EQ(t.PositionAt(4.0), Eigen::Vector3d(50, 0, 0));
  EXPECT_EQ(t.VelocityAt(3.0), Eigen::Vector3d::Zero());
  // 0.5 m/s: 3 m east in 6 s, then 4 m north in 8 s, then it stays.
  EXPECT_LT((t.PositionAt(7.0) - Eigen::Vector3d(50, 1.5, 0)).norm(), 1e-12);
  EXPECT_LT((t.VelocityAt(7.0) - Eigen::Vector3d(0, 0.5, 0)).norm(), 1e-12);
  EXPECT_LT((t.PositionAt(14.0) - Eigen::Vector3d(52, 3, 0)).norm(), 1e-12);
  EXPECT_LT((t.VelocityAt(14.0) - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(t.PositionAt(18.0), Eigen::Vector3d(54, 3, 0));
  EXPECT_EQ(t.PositionAt(100.0), Eigen::Vector3d(54, 3, 0));
  EXPECT_EQ(t.VelocityAt(100.0), Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(t.TravelTimeS(), 14.0);
  // A static target is where it is at every time.
  const TargetSpec& shed = s.other_targets[0];
  EXPECT_EQ(shed.role, TargetRole::kSecondary);
  EXPECT_FALSE(shed.moves());
  EXPECT_EQ(shed.PositionAt(12.3), Eigen::Vector3d(40, -6, -1));
  EXPECT_EQ(s.other_targets[1].role, TargetRole::kDecoy);
  EXPECT_EQ(s.TargetKey(0), "target");
  EXPECT_EQ(s.TargetKey(2), "targets[1]");
}

TEST(TargetTrack, ThePrintedScenarioLoadsBackToTheSameTargets) {
  const Scenario s = LoadScenarioFromString(kBase, "t.yaml");
  const Scenario back = LoadScenarioFromString(PrintResolvedScenario(s), "printed.yaml");
  const auto a = s.AllTargets(), b = back.AllTargets();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]->name, b[i]->name);
    EXPECT_EQ(a[i]->role, b[i]->role);
    EXPECT_EQ(a[i]->tag_id, b[i]->tag_id);
    EXPECT_EQ(a[i]->p_in_nav, b[i]->p_in_nav);
    EXPECT_EQ(a[i]->shot_time_s, b[i]->shot_time_s);
    ASSERT_EQ(a[i]->moves(), b[i]->moves());
    if (a[i]->moves()) {
      EXPECT_EQ(a[i]->track->points_in_nav, b[i]->track->points_in_nav);
      EXPECT_EQ(a[i]->track->speed_mps, b[i]->track->speed_mps);
      EXPECT_EQ(a[i]->track->start_time_s, b[i]->track->start_time_s);
    }
  }
}

std::string With(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(TargetTrack, BadTargetsAreRefusedNamingTheKeyAndTheFix) {
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"{name: shed, north_m: 40",
       "{name: shed, track: {speed_mps: 1, points: [{}, {north_m: 1}]}, north_m: 40",
       "a moving target starts at its track's first point"},
      {"role: decoy\n", "role: decoy\n    shot_time_s: 3\n", "a decoy is never geolocated"},
      {"role: decoy", "role: primary", "the primary target is the `target:` block"},
      {"name: shed", "name: truck", "targets[0].name \"truck\" is used by an earlier target"},
      {"name: shed", "name: goi", "is reserved"},
      {"name: shed", "name: \"a b\"", "targets[0].name must be 1 to 64 of"},
      {"speed_mps: 2,", "speed_mps: 0,", "targets[1].track.speed_mps must be in (0, 300] m/s"},
      {"start_time_s: 4", "start_time_s: 40",
       "target.track.start_time_s must be within the flight"},
      {"{north_m: 50, east_m: 3}, {north_m: 54", "{north_m: 50, east_m: 0}, {north_m: 54",
       "target.track.points[1] repeats the point before it"},
      {"shot_time_s: 25", "shot_time_s: 60", "targets[0].shot_time_s must be within the flight"},
      {"[{north_m: 30, east_m: 8}, {north_m: 30, east_m: -8}]", "[{north_m: 30}]",
       "a track needs at least 2"},
      {"{name: shed, north_m: 40, east_m: -6, down_m: -1, shot_time_s: 25}",
       "{name: shed, north_m: 40, east_m: -6}", "missing required key 'shot_time_s'"},
  };
  for (const Case& c : cases) {
    const std::string error = LoadError(With(c.from, c.to));
    EXPECT_NE(error.find(c.expect), std::string::npos)
        << "replacing '" << c.from << "': got '" << error << "', expected '" << c.expect << "'";
    EXPECT_NE(error.find("t.yaml"), std::string::npos) << error;
  }
}

// The rendered world: each target names its tag; the tag sits where the
// target starts; a moving tag rides a level track over a plane.
const std::string kWorld = R"(
world:
  ground: {kind: plane}
  tags:
    - {id: 0, size_m: 1.5, role: goi}
    - {id: 1, size_m: 1.5, north_m: 50, role: target}
    - {id: 2, size_m: 1.5, north_m: 40, east_m: -6, down_m: -1, role: target}
    - {id: 3, size_m: 1.5, north_m: 30, east_m: 8, role: target}
)";

std::string Tagged() {
  std::string s = kBase + kWorld;
  for (const auto& [from, to] : std::initializer_list<std::pair<std::string, std::string>>{
           {"name: truck\n", "name: truck\n  tag_id: 1\n"},
           {"{name: shed,", "{name: shed, tag_id: 2,"},
           {"role: decoy\n", "role: decoy\n    tag_id: 3\n"}}) {
    s.replace(s.find(from), from.size(), to);
  }
  return s;
}

TEST(TargetTags, EachTargetIsMarkedByTheTagItNames) {
  const Scenario s = LoadScenarioFromString(Tagged(), "t.yaml");
  EXPECT_EQ(s.TagOfTarget(0), 1);
  EXPECT_EQ(s.TagOfTarget(1), 2);
  EXPECT_EQ(s.TagOfTarget(2), 3);
  EXPECT_EQ(s.TagOfTarget(3), -1);

  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"  tag_id: 1\n", "", "target.tag_id is missing: with several targets each names"},
      {"tag_id: 2,", "tag_id: 7,", "targets[0].tag_id 7 names no world.tags item"},
      {"tag_id: 2,", "tag_id: 1,", "targets[0].tag_id 1 is an earlier target's"},
      {"north_m: 40, east_m: -6, down_m: -1, role: target",
       "north_m: 41, east_m: -6, down_m: -1, role: target",
       "world.tags[2] marks targets[0] (\"shed\") but its centre (41, -6, -1) is not the target's"},
      {"{id: 3, size_m: 1.5, north_m: 30, east_m: 8, role: target}",
       "{id: 3, size_m: 1.5, north_m: 30, east_m: 8, role: target}\n    - {id: 4, size_m: 1, role: "
       "target}",
       "world.tags[4] has role target (id 4) but no target names it"},
      {"{north_m: 30, east_m: -8}", "{north_m: 30, east_m: -8, down_m: -2}",
       "targets[1].track.points[1].down_m is -2 but its tag lies at down_m 0"},
      {"ground: {kind: plane}", "ground: {kind: tilted_plane, slope_deg: 0}",
       "a moving target's tag is drawn over world.ground.kind: plane only"},
  };
  for (const Case& c : cases) {
    std::string yaml = Tagged();
    const size_t at = yaml.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    const std::string error = LoadError(yaml.replace(at, c.from.size(), c.to));
    EXPECT_NE(error.find(c.expect), std::string::npos)
        << "replacing '" << c.from << "': got '" << error << "', expected '" << c.expect << "'";
  }
}

TEST(TargetTags, ALoneTargetKeepsTheOneRoleTargetTag) {
  // Every scenario before `targets:` existed: no tag_id, one role: target tag.
  const std::string yaml = R"(
maneuver: overflight
camera: {mount: forward, width_px: 640, height_px: 480, fov_deg: 30}
flight: {path: line, line: {start_north_m: -100, length_m: 115}}
goi: {}
target: {north_m: 58, east_m: 5, shot_time_s: 31.98}
world:
  tags: [{id: 0, size_m: 1.5, role: goi}, {id: 9, size_m: 1.5, north_m: 58, east_m: 5, role: target}]
)";
  const Scenario s = LoadScenarioFromString(yaml, "t.yaml");
  EXPECT_EQ(s.TagOfTarget(0), 1);
  std::string moved = yaml;
  moved.replace(moved.find("north_m: 58, east_m: 5, role"), 28, "north_m: 57, east_m: 5, role");
  EXPECT_NE(LoadError(moved).find("world.tags[1] has role target but its centre (57, 5, 0) is not "
                                  "target (58, 5, 0)"),
            std::string::npos)
      << LoadError(moved);
}

}  // namespace
}  // namespace geoloc::scenes
