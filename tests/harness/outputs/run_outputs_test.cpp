#include "geoloc/harness/outputs/run_outputs.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/sources/synthetic_source.h"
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

  const fs::path parent = fs::temp_directory_path() / "geoloc_run_outputs_test";
  fs::remove_all(parent);
  fs::create_directories(parent);
  const fs::path dir = parent / "out";
  for (int pass = 0; pass < 2; ++pass) {  // a new directory, then replacing the old set
    StagedDirectory staged(dir.string(), "report.md", "--out");
    WriteRunOutputs(staged.staging(), o);
    staged.Publish();
  }
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_TRUE(e.is_regular_file()) << e.path();
  }
  EXPECT_EQ(files, 4);
  int entries = 0;  // no staging directory left beside it
  for (const auto& e : fs::directory_iterator(parent)) entries += e.path() != dir;
  EXPECT_EQ(entries, 0);
  fs::remove_all(parent);
}

TEST(RunOutputs, FailedRunWritesAReportMarkedFailedAndNoEstimate) {
  const scenes::Scenario s = scenes::LoadScenario(
      std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml", {"goi.east_m=400"});
  SyntheticObservationSource source(s, 1, 0);
  const Observations obs = CollectObservations(s, source);
  const RunResult r = EstimateAndScore(s, obs, 0);
  const RunOutputs o = FormatRunOutputs(s, obs, r, "synthetic", "no method located the target");
  EXPECT_TRUE(o.estimate_json.empty());
  EXPECT_NE(o.report_md.find("FAILED: no method located the target"), std::string::npos);
  EXPECT_FALSE(o.detections_csv.empty());
  EXPECT_FALSE(o.measurements_csv.empty());
}

TEST(StagedDirectory, RefusesADirectoryGeolocDidNotWrite) {
  const fs::path dir = fs::temp_directory_path() / "geoloc_staged_foreign";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "thesis.tex") << "precious";
  EXPECT_THROW(StagedDirectory(dir.string(), "report.md", "--out"), OutputPathError);
  EXPECT_TRUE(fs::exists(dir / "thesis.tex"));
  EXPECT_THROW(RefuseDirectoryHoldingInputs(dir.string(), {(dir / "s.yaml").string()}, "--out"),
               OutputPathError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace geoloc::harness
