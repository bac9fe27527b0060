#include "geoloc/harness/run_outputs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "geoloc/harness/synthetic_source.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

namespace fs = std::filesystem;

TEST(RunOutputs, WritesFourFilesAndNoStaging) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  SyntheticObservationSource source(s, 1, 0);
  const Observations obs = CollectObservations(s, source);
  const RunResult r = EstimateAndScore(s, obs, 0);
  const RunOutputs o = FormatRunOutputs(s, obs, r, "synthetic");

  const nlohmann::json j = nlohmann::json::parse(o.estimate_json);
  ASSERT_TRUE(j["methods"]["paper"]["ok"].get<bool>());
  const double lat = j["methods"]["paper"]["target_wgs84"]["latitude_deg"];
  EXPECT_NEAR(lat, s.geodetic_origin.latitude_deg, 0.01);  // within ~1 km of the origin
  EXPECT_EQ(j["frames"], obs.frames_flown);
  // Two detection lines (GOI and target) per frame, plus the header.
  EXPECT_EQ(std::count(o.detections_csv.begin(), o.detections_csv.end(), '\n'),
            2 * obs.frames_flown + 1);
  EXPECT_EQ(std::count(o.measurements_csv.begin(), o.measurements_csv.end(), '\n'),
            obs.frames_flown + 1);

  const fs::path dir = fs::temp_directory_path() / "geoloc_run_outputs_test";
  fs::remove_all(dir);
  WriteRunOutputs(dir.string(), o);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_TRUE(e.is_regular_file()) << e.path();  // no staging directory left behind
  }
  EXPECT_EQ(files, 4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace geoloc::harness
