// --set on list items (world.tags[1].size_m=2), the scenario text a study
// records (OverriddenScenarioText), and estimator.noise_model, the noise the
// estimators assume.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoloc/scenes/scenario_loader.h"
#include "geoloc_test/scenario_text.h"

namespace geoloc::scenes {
namespace {

using test::ErrorOf;
using test::ErrorOfFile;
using test::kMinimal;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string TagsFile() { return std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/loiter_tags.yaml"; }

// kMinimal with a world of two tags.
std::string WithTags() {
  return std::string(kMinimal) +
         "world:\n"
         "  tags:\n"
         "    - {id: 0, size_m: 1.5, role: goi}\n"
         "    - {id: 1, size_m: 1.5, north_m: 10, role: target}\n";
}

TEST(ListOverride, SetsAListItemsKey) {
  const Scenario s =
      LoadScenario(TagsFile(), {"world.tags[1].size_m=2.5", "world.tags[0].yaw_deg=7"});
  ASSERT_EQ(s.world.tags.size(), 4u);
  EXPECT_DOUBLE_EQ(s.world.tags[1].size_m, 2.5);
  EXPECT_DOUBLE_EQ(s.world.tags[0].yaw_deg, 7.0);
  // The other items and keys are untouched.
  const Scenario plain = LoadScenario(TagsFile());
  EXPECT_DOUBLE_EQ(s.world.tags[0].size_m, plain.world.tags[0].size_m);
  EXPECT_DOUBLE_EQ(s.world.tags[1].yaw_deg, plain.world.tags[1].yaw_deg);
  EXPECT_DOUBLE_EQ(s.world.tags[2].size_m, plain.world.tags[2].size_m);
  // Spaces around the parts are trimmed, like those around keys.
  const Scenario spaced =
      LoadScenarioFromString(WithTags(), "x.yaml", {" world . tags[ 1 ] . size_m = 3"});
  EXPECT_DOUBLE_EQ(spaced.world.tags[1].size_m, 3.0);
}

TEST(ListOverride, ReplacesAWholeItem) {
  const Scenario s =
      LoadScenarioFromString(WithTags(), "x.yaml",
                             {"world.tags[1]={id: 5, size_m: 0.5, north_m: 10, role: target}",
                              "estimator.methods=[usual, paper]", "estimator.methods[1]=joint"});
  EXPECT_EQ(s.world.tags[1].id, 5);
  EXPECT_DOUBLE_EQ(s.world.tags[1].size_m, 0.5);
  EXPECT_EQ(s.estimator.methods, (std::vector<std::string>{"usual", "joint"}));
}

TEST(ListOverride, ErrorsNameTheOverride) {
  EXPECT_EQ(ErrorOf(WithTags(), {"world.tags[2].size_m=1"}),
            "--set world.tags[2].size_m=1: index 2 is out of range: 'world.tags' has 2 item(s) "
            "(indices 0 to 1); an override replaces an item, it does not add one");
  EXPECT_EQ(ErrorOf(kMinimal, {"camera[0].width_px=1"}),
            "--set camera[0].width_px=1: 'camera' holds a map, not a list, so it has no item [0]");
  EXPECT_EQ(ErrorOf(kMinimal, {"camera.width_px[0]=1"}),
            "--set camera.width_px[0]=1: 'camera.width_px' holds '640', not a list, so it has "
            "no item [0]");
  EXPECT_THAT(ErrorOf(kMinimal, {"world.tags[0].size_m=1"}),
              StartsWith("--set world.tags[0].size_m=1: 'world.tags' is not in the scenario, so "
                         "it has no item [0]; an index addresses an item of an existing list"));
  for (const char* bad : {"world.tags[-1].size_m=1", "world.tags[x].size_m=1",
                          "world.tags[].size_m=1", "world.tags[1.size_m=1", "world.tags[1]x=1"}) {
    EXPECT_THAT(ErrorOf(WithTags(), {bad}),
                StartsWith(std::string("--set ") + bad + ": malformed override; "))
        << bad;
  }
  EXPECT_THAT(ErrorOf(WithTags(), {"world.tags[0]=3"}),
              StartsWith("--set world.tags[0]=3: world.tags[0]: expected a map of keys"));
  // A bad key inside an item names the override, with the item's path.
  EXPECT_THAT(ErrorOf(WithTags(), {"world.tags[1].size=2"}),
              StartsWith("--set world.tags[1].size=2: unknown key 'size' in 'world.tags[1]'"));
  // Range checks say which item.
  EXPECT_THAT(ErrorOfFile(TagsFile(), {"world.tags[1].size_m=0"}),
              HasSubstr("world.tags[1].size_m must be > 0 (got 0)"));
}

TEST(OverriddenScenarioText, HoldsEveryOverrideAndLoadsToTheSameScenario) {
  const std::vector<std::string> sets = {"sensors.sigma_px=0.25", "world.tags[1].size_m=2",
                                         "estimator.linearization=iterated"};
  const std::string text = OverriddenScenarioText(WithTags(), "x.yaml", sets);
  EXPECT_THAT(text, HasSubstr("sigma_px: 0.25"));
  EXPECT_THAT(text, HasSubstr("iterated"));
  const Scenario from_text = LoadScenarioFromString(text, "resolved.yaml");
  const Scenario direct = LoadScenarioFromString(WithTags(), "x.yaml", sets);
  EXPECT_DOUBLE_EQ(from_text.sensors.sigma_px, 0.25);
  EXPECT_DOUBLE_EQ(from_text.world.tags[1].size_m, 2.0);
  EXPECT_EQ(from_text.estimator.linearization, direct.estimator.linearization);
  EXPECT_EQ(from_text.target.p_in_nav, direct.target.p_in_nav);
  // The same text for the same input, and the override's errors.
  EXPECT_EQ(text, OverriddenScenarioText(WithTags(), "x.yaml", sets));
  try {
    OverriddenScenarioText(WithTags(), "x.yaml", {"world.tags[9].size_m=1"});
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), StartsWith("--set world.tags[9].size_m=1: index 9 is out of range"));
  }
}

TEST(NoiseModel, DefaultsToTheSensorsAndOverridesEachSigma) {
  const Scenario plain = LoadScenarioFromString(kMinimal, "x.yaml");
  const SensorSpec same = plain.estimator.noise_model.Applied(plain.sensors);
  EXPECT_EQ(same.sigma_px, plain.sensors.sigma_px);
  EXPECT_EQ(same.sigma_yaw_deg, plain.sensors.sigma_yaw_deg);

  const Scenario s =
      LoadScenarioFromString(kMinimal, "x.yaml",
                             {"sensors.sigma_yaw_deg=0", "estimator.noise_model.sigma_yaw_deg=2",
                              "estimator.noise_model.sigma_px=0.5"});
  const SensorSpec assumed = s.estimator.noise_model.Applied(s.sensors);
  EXPECT_DOUBLE_EQ(assumed.sigma_yaw_deg, 2.0);
  EXPECT_DOUBLE_EQ(assumed.sigma_px, 0.5);
  EXPECT_DOUBLE_EQ(assumed.sigma_baro_m, s.sensors.sigma_baro_m);  // unset: the sensors'
  EXPECT_DOUBLE_EQ(s.sensors.sigma_yaw_deg, 0.0);                  // the simulated noise stays

  EXPECT_THAT(ErrorOf(kMinimal, {"estimator.noise_model.sigma_px=-1"}),
              HasSubstr("estimator.noise_model.sigma_px must be >= 0 (got -1)"));
  EXPECT_THAT(ErrorOf(kMinimal, {"estimator.noise_model.sigma_pxx=1"}),
              HasSubstr("unknown key 'sigma_pxx' in 'estimator.noise_model'"));
}

}  // namespace
}  // namespace geoloc::scenes
