// The resolved scenario of `geoloc scenario check` (scenario_printer.h)
// read back by the real loader: the same scenario, and printed again the
// same text.
#include "geoloc/scenes/scenario_printer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "geoloc/scenes/scenario_loader.h"
#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

using ::testing::HasSubstr;

void ExpectSame(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.maneuver, b.maneuver);
  EXPECT_EQ(a.camera.mount, b.camera.mount);
  EXPECT_EQ(a.camera.depression_deg, b.camera.depression_deg);
  EXPECT_EQ(a.camera.intrinsics.fx_px, b.camera.intrinsics.fx_px);  // exact: shortest round trip
  EXPECT_EQ(a.camera.intrinsics.cy_px, b.camera.intrinsics.cy_px);
  EXPECT_EQ(a.camera.intrinsics.distortion.k1, b.camera.intrinsics.distortion.k1);
  EXPECT_EQ(a.flight.path, b.flight.path);
  EXPECT_EQ(a.flight.speed_mps, b.flight.speed_mps);
  EXPECT_EQ(a.flight.line.length_m, b.flight.line.length_m);
  EXPECT_EQ(a.flight.arc.direction, b.flight.arc.direction);
  EXPECT_EQ(a.sensors.sigma_px, b.sensors.sigma_px);
  EXPECT_EQ(a.target.shot_time_s, b.target.shot_time_s);
  EXPECT_EQ(a.target.p_in_nav, b.target.p_in_nav);
  EXPECT_EQ(a.estimator.methods, b.estimator.methods);
  EXPECT_EQ(a.has_world, b.has_world);
  ASSERT_EQ(a.world.tags.size(), b.world.tags.size());
  for (size_t i = 0; i < a.world.tags.size(); ++i) {
    EXPECT_EQ(a.world.tags[i].family, b.world.tags[i].family);
    EXPECT_EQ(a.world.tags[i].size_m, b.world.tags[i].size_m);
    EXPECT_EQ(a.world.tags[i].role, b.world.tags[i].role);
  }
  EXPECT_EQ(a.world.models.size(), b.world.models.size());
  const GroundSpec &ga = a.world.ground, &gb = b.world.ground;
  EXPECT_EQ(ga.kind, gb.kind);
  EXPECT_EQ(ga.down_m, gb.down_m);
  EXPECT_EQ(ga.north_m, gb.north_m);
  EXPECT_EQ(ga.east_m, gb.east_m);
  EXPECT_EQ(ga.slope_deg, gb.slope_deg);
  EXPECT_EQ(ga.aspect_deg, gb.aspect_deg);
  EXPECT_EQ(ga.file, gb.file);
  EXPECT_EQ(ga.resolution_m, gb.resolution_m);
  EXPECT_EQ(ga.height_scale_m, gb.height_scale_m);
  EXPECT_EQ(a.render.noise.electrons_at_white, b.render.noise.electrons_at_white);
  EXPECT_EQ(a.render.region, b.render.region);
}

TEST(ScenarioPrinter, ResolvedTextLoadsToTheSameScenario) {
  namespace fs = std::filesystem;
  int printed = 0;
  for (const char* dir : {"scenes/paper", "scenes/tags", "scenes/templates"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(GEOLOC_SOURCE_DIR) / dir)) {
      if (entry.path().extension() != ".yaml") continue;
      const Scenario s = LoadScenario(entry.path().string());
      const std::string text = PrintResolvedScenario(s);
      const Scenario back = LoadScenarioFromString(text, entry.path().string() + " (resolved)");
      ExpectSame(s, back);
      EXPECT_EQ(PrintResolvedScenario(back), text) << entry.path();
      ++printed;
    }
  }
  EXPECT_GE(printed, 6);
}

TEST(ScenarioPrinter, TiltedPlaneGroundLoadsBack) {
  const Scenario s = LoadScenarioFromString(
      std::string(test::kMinimal) +
          "world:\n  ground: {kind: tilted_plane, down_m: -1.5, north_m: 3, east_m: -4, "
          "slope_deg: 2.5, aspect_deg: 210}\n",
      "x.yaml");
  const std::string text = PrintResolvedScenario(s);
  const Scenario back = LoadScenarioFromString(text, "x.yaml (resolved)");
  ExpectSame(s, back);
  EXPECT_EQ(PrintResolvedScenario(back), text);
  EXPECT_NE(text.find("kind: tilted_plane"), std::string::npos) << text;
}

TEST(ScenarioPrinter, FillsEveryDefaultWithItsUnit) {
  const Scenario s = LoadScenarioFromString(
      "maneuver: overflight\n"
      "camera: {mount: forward, width_px: 640, height_px: 480, fov_deg: 60}\n"
      "flight: {path: line, line: {}}\n"
      "goi: {}\n"
      "target: {north_m: 10, shot_time_s: 5}\n",
      "x.yaml");
  const std::string text = PrintResolvedScenario(s);
  EXPECT_THAT(text, HasSubstr("depression_deg: 45"));  // the default
  EXPECT_THAT(text, HasSubstr("frame_rate_hz: 4"));
  EXPECT_THAT(text, HasSubstr("# Hz"));
  EXPECT_THAT(text, HasSubstr("length_m: 100"));
  EXPECT_THAT(text, HasSubstr("shot_time_s: 5"));
  EXPECT_THAT(text, HasSubstr("snaps to the nearest frame"));
  EXPECT_THAT(text, HasSubstr("methods: [usual, terrain, paper, joint, joint_fused]"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("world:")));  // synthetic: no world
}

}  // namespace
}  // namespace geoloc::scenes
