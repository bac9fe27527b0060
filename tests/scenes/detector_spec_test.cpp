// `detector:` and `renderer:`: the rendered mode's settings.
#include <gtest/gtest.h>

#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::scenes {
namespace {

const std::string kTags = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml";

TEST(DetectorSpec, DefaultsAndOverrides) {
  const Scenario d = LoadScenario(kTags);
  EXPECT_EQ(d.detector.quad_decimate, 1.0);
  EXPECT_EQ(d.detector.max_hamming, 0);
  EXPECT_EQ(d.renderer, RendererBackend::kEmbree);
  const Scenario s = LoadScenario(
      kTags, {"detector.quad_decimate=2", "detector.max_hamming=1", "renderer=osmesa"});
  EXPECT_EQ(s.detector.quad_decimate, 2.0);
  EXPECT_EQ(s.detector.max_hamming, 1);
  EXPECT_EQ(s.renderer, RendererBackend::kOsmesa);
}

void ExpectError(const std::vector<std::string>& sets, const std::string& fragment) {
  try {
    LoadScenario(kTags, sets);
    FAIL() << "expected an error containing: " << fragment;
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(DetectorSpec, OutOfRangeSettingsAreClearErrors) {
  ExpectError({"detector.quad_decimate=0.5"}, "detector.quad_decimate must be in [1, 16]");
  ExpectError({"detector.max_hamming=4"}, "detector.max_hamming must be in [0, 3]");
  ExpectError({"detector.threads=0"}, "detector.threads must be 1");
  ExpectError({"detector.threads=2"}, "crashed intermittently");
  ExpectError({"detector.quad_decimat=2"}, "did you mean 'quad_decimate'");
  ExpectError({"renderer=vulkan"}, "allowed: embree, osmesa");
}

}  // namespace
}  // namespace geoloc::scenes
