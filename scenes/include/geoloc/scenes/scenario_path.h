#pragma once
// Paths written in a scenario file (a world's textures and glTF models).
#include <string>
#include <vector>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

// Resolves a path written in a scenario file: relative paths are taken from
// the scenario file's directory (the working directory for a scenario built
// in code).
std::string ResolveScenarioPath(const Scenario& scenario, const std::string& path);

// The files a command reads from a scenario, so that no output is allowed
// to overwrite one: `scenario_path` and every asset its world names.
std::vector<std::string> ScenarioInputPaths(const std::string& scenario_path,
                                            const Scenario& scenario);

}  // namespace geoloc::scenes
