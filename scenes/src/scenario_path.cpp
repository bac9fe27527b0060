#include "geoloc/scenes/scenario_path.h"

#include <filesystem>

namespace geoloc::scenes {

std::string ResolveScenarioPath(const Scenario& scenario, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || scenario.source_path.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(scenario.source_path).parent_path() / p)
      .lexically_normal()
      .string();
}

std::vector<std::string> ScenarioInputPaths(const std::string& scenario_path,
                                            const Scenario& scenario) {
  std::vector<std::string> paths = {scenario_path};
  if (!scenario.has_world) return paths;
  const WorldSpec& w = scenario.world;
  for (const std::string* p : {&w.ground.texture, &w.ground.gltf}) {
    if (!p->empty()) paths.push_back(ResolveScenarioPath(scenario, *p));
  }
  for (const ModelSpec& m : w.models) paths.push_back(ResolveScenarioPath(scenario, m.gltf));
  return paths;
}

}  // namespace geoloc::scenes
