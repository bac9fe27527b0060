#pragma once
// The starting files of `geoloc scenario new --template NAME`, bundled under
// scenes/templates/ (installed with the other scenes; app/data_files.h).
// Adding a template is one file there and one line here; tests/cli/
// scenario_check.sh checks that every file there is listed and feasible.
#include <string>
#include <utility>
#include <vector>

namespace geoloc::app {

// name -> file, relative to the data directory.
inline const std::vector<std::pair<std::string, std::string>>& ScenarioTemplates() {
  static const std::vector<std::pair<std::string, std::string>> templates = {
      {"overflight", "scenes/templates/overflight.yaml"},
      {"loiter", "scenes/templates/loiter.yaml"},
      {"waypoints", "scenes/templates/waypoints.yaml"},
      {"gimbal", "scenes/templates/gimbal.yaml"},
  };
  return templates;
}

}  // namespace geoloc::app
