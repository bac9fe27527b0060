// The region a rendered `geoloc run` traces (RunRenderRegion,
// docs/scenario-format.md `render.region`): tag windows unless an output
// needs whole frames, the scenario sets the region, or the renderer is
// OSMesa; and the mode names' one table (SourceMode).
#include <gtest/gtest.h>

#include <string>

#include "geoloc/harness/pipeline/scenario_flight.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

using scenes::RenderRegion;

scenes::Scenario Tags(const std::vector<std::string>& sets = {}) {
  return scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
                              sets);
}

TEST(RunRenderRegion, TagWindowsUnlessAnOutputNeedsWholeFrames) {
  const scenes::Scenario s = Tags();
  ASSERT_EQ(s.render.region, RenderRegion::kDefault);
  EXPECT_EQ(RunRenderRegion(s, false), RenderRegion::kTags);
  EXPECT_EQ(RunRenderRegion(s, true), RenderRegion::kFull);
  ScenarioFlightOptions o;
  EXPECT_FALSE(o.NeedsWholeFrames());
  o.save_frames = true;
  EXPECT_TRUE(o.NeedsWholeFrames());
  o.save_frames = false;
  o.export_dir = "ds";
  EXPECT_TRUE(o.NeedsWholeFrames());
}

TEST(RunRenderRegion, TheScenarioSettingWins) {
  for (const bool whole : {false, true}) {
    EXPECT_EQ(RunRenderRegion(Tags({"render.region=tags"}), whole), RenderRegion::kTags);
    EXPECT_EQ(RunRenderRegion(Tags({"render.region=full"}), whole), RenderRegion::kFull);
  }
}

TEST(RunRenderRegion, OsmesaTracesWholeFrames) {
  EXPECT_EQ(RunRenderRegion(Tags({"renderer=osmesa"}), false), RenderRegion::kFull);
}

TEST(SourceMode, OneTableBothWays) {
  for (const SourceMode m :
       {SourceMode::kAuto, SourceMode::kRendered, SourceMode::kSynthetic, SourceMode::kRecorded}) {
    EXPECT_EQ(SourceModeFromName(SourceModeName(m)), m) << SourceModeName(m);
  }
  EXPECT_STREQ(SourceModeName(SourceMode::kRendered), "rendered");
  EXPECT_STREQ(SourceModeName(SourceMode::kSynthetic), "synthetic");
  EXPECT_STREQ(SourceModeName(SourceMode::kRecorded), "recorded");
  EXPECT_FALSE(SourceModeFromName("Rendered").has_value());
  EXPECT_EQ(ResolveSourceMode(SourceMode::kAuto, true), SourceMode::kRendered);
  EXPECT_EQ(ResolveSourceMode(SourceMode::kAuto, false), SourceMode::kSynthetic);
  EXPECT_EQ(ResolveSourceMode(SourceMode::kSynthetic, true), SourceMode::kSynthetic);
}

TEST(ScenarioFlightOptions, CheckNamesTheOption) {
  ScenarioFlightOptions o;
  o.scenario_path = "s.yaml";
  o.out_dir = "out";
  EXPECT_EQ(o.Check(), "");
  o.mode = SourceMode::kRecorded;
  EXPECT_NE(o.Check().find("--mode recorded"), std::string::npos) << o.Check();
  o.mode = SourceMode::kAuto;
  o.threads = -1;
  EXPECT_NE(o.Check().find("--threads"), std::string::npos) << o.Check();
}

}  // namespace
}  // namespace geoloc::harness
