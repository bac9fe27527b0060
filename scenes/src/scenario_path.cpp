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

}  // namespace geoloc::scenes
