#pragma once
// A small valid scenario, kMinimal, that the scenes tests break one line at
// a time (Edited), and the message of loading the result (ErrorOf): shared
// by the loader's tests and the checked-YAML engine's, which read the same
// documents.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::test {

inline std::string PaperFile(const std::string& name) {
  return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/" + name;
}

// A small valid scenario; the tests break one line of it at a time.
inline const char* const kMinimal =
    "maneuver: overflight\n"          // 1
    "camera:\n"                       // 2
    "  mount: forward\n"              // 3
    "  width_px: 640\n"               // 4
    "  height_px: 480\n"              // 5
    "  fov_deg: 60\n"                 // 6
    "flight:\n"                       // 7
    "  path: line\n"                  // 8
    "  line:\n"                       // 9
    "    length_m: 100\n"             // 10
    "goi: {north_m: 0, east_m: 0}\n"  // 11
    "target:\n"                       // 12
    "  north_m: 10\n"                 // 13
    "  shot_time_s: 5\n";             // 14

// kMinimal with `from` replaced by `to` (which may be several lines or none).
inline std::string Edited(const std::string& from, const std::string& to) {
  std::string text = kMinimal;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The ScenarioError message of loading `text`, or "" when it loads.
inline std::string ErrorOf(const std::string& text,
                           const std::vector<std::string>& overrides = {}) {
  try {
    scenes::LoadScenarioFromString(text, "x.yaml", overrides);
  } catch (const scenes::ScenarioError& e) {
    return e.what();
  }
  return "";
}

inline std::string ErrorOfFile(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    scenes::LoadScenario(path, overrides);
  } catch (const scenes::ScenarioError& e) {
    return e.what();
  }
  return "";
}

}  // namespace geoloc::test
