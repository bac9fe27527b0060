#pragma once
// The files a command reads, so that no output is allowed to overwrite one:
// the scenario file and every asset its world names.
#include <string>
#include <vector>

#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/scenario_path.h"

namespace geoloc::app {

inline std::vector<std::string> InputPaths(const std::string& scenario_path,
                                           const scenes::Scenario& scenario) {
  std::vector<std::string> paths = {scenario_path};
  if (!scenario.has_world) return paths;
  const scenes::WorldSpec& w = scenario.world;
  for (const std::string* p : {&w.ground.texture, &w.ground.gltf}) {
    if (!p->empty()) paths.push_back(scenes::ResolveScenarioPath(scenario, *p));
  }
  for (const scenes::ModelSpec& m : w.models) {
    paths.push_back(scenes::ResolveScenarioPath(scenario, m.gltf));
  }
  return paths;
}

}  // namespace geoloc::app
