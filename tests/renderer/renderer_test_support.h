#pragma once
// What the renderer's test files share: the bundled tag scenario made
// small, a scratch directory, a file's bytes, a world's error message.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::renderer::test {

inline std::string Source(const std::string& rel) {
  return std::string(GEOLOC_SOURCE_DIR) + "/" + rel;
}

// The bundled scenario, made small.
inline scenes::Scenario Bundled(std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"camera.width_px=160", "camera.height_px=120"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return scenes::LoadScenario(Source("scenes/tags/overflight_tags.yaml"), sets);
}

inline std::string TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_renderer_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline std::string WorldErrorOf(const scenes::Scenario& s) {
  try {
    EmbreeFrameRenderer r(s, 1);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace geoloc::renderer::test
