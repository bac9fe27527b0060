#pragma once
// Paths written in a scenario file (a world's textures and glTF models).
#include <string>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

// Resolves a path written in a scenario file: relative paths are taken from
// the scenario file's directory (the working directory for a scenario built
// in code).
std::string ResolveScenarioPath(const Scenario& scenario, const std::string& path);

}  // namespace geoloc::scenes
