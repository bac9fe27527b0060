// The outputs of a run whose truth is not known (a recorded dataset):
// nothing unknown is written or scored.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "geoloc/harness/outputs/geo_exports.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

struct Outputs {
  RunOutputs run;
  GeoExports geo;
};

Outputs Format(const TruthKnown& known) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  SyntheticObservationSource source(s, 1, 0);
  Observations obs = CollectObservations(s, source);
  obs.truth_known = known;
  const RunResult r = EstimateAndScore(s, obs, 0);
  return {FormatRunOutputs(s, obs, r, "recorded"), FormatGeoExports(s, obs, r, {})};
}

TEST(UnknownTruth, NothingUnknownIsWritten) {
  TruthKnown none;
  none.camera_pose = none.points = none.yaw_bias = none.h = false;
  const Outputs o = Format(none);
  const nlohmann::json j = nlohmann::json::parse(o.run.estimate_json);
  EXPECT_FALSE(j.contains("truth"));
  for (const auto& [name, m] : j["methods"].items()) {
    ASSERT_TRUE(m["ok"].get<bool>()) << name;
    EXPECT_TRUE(m.contains("target_in_nav_m")) << name;
    EXPECT_FALSE(m.contains("target_error_ned_m")) << name;
    EXPECT_FALSE(m.contains("yaw_bias_error_deg")) << name;
    EXPECT_FALSE(m.contains("h_error_m")) << name;
  }
  // detections.csv: no in_view, truth pixel or error (columns 4, 7, 8, 11).
  std::istringstream lines(o.run.detections_csv);
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  std::vector<std::string> cells;
  std::stringstream cut(first + ",");
  for (std::string c; std::getline(cut, c, ',');) cells.push_back(c);
  ASSERT_EQ(cells.size(), 11u) << first;
  EXPECT_EQ(cells[3], "");
  EXPECT_EQ(cells[6], "");
  EXPECT_EQ(cells[7], "");
  EXPECT_EQ(cells[10], "");
  EXPECT_NE(o.run.report_md.find("No target truth"), std::string::npos);
  const nlohmann::json g = nlohmann::json::parse(o.geo.geojson);
  for (const nlohmann::json& f : g["features"]) {
    EXPECT_FALSE(f["properties"]["truth"].get<bool>());
    EXPECT_FALSE(f["properties"].contains("error_ned_m"));
  }
  EXPECT_EQ(o.geo.kml.find("truth_goi"), std::string::npos);
  EXPECT_EQ(o.geo.kml.find("error_north_m"), std::string::npos);
}

TEST(UnknownTruth, AKnownPartIsScored) {
  TruthKnown points_only;
  points_only.camera_pose = points_only.yaw_bias = points_only.h = false;
  const nlohmann::json j = nlohmann::json::parse(Format(points_only).run.estimate_json);
  EXPECT_TRUE(j["truth"].contains("target_in_nav_m"));
  EXPECT_FALSE(j["truth"].contains("h_m"));
  EXPECT_TRUE(j["methods"]["paper"].contains("target_error_ned_m"));
  EXPECT_FALSE(j["methods"]["paper"].contains("h_error_m"));
}

}  // namespace
}  // namespace geoloc::harness
