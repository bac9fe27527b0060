#include "geoloc/renderer/gltf_terrain.h"

#include <memory>
#include <string>
#include <vector>

#include "geoloc/scenes/heightmap_reader.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_path.h"

namespace geoloc::renderer {

scenes::Terrain GltfTerrain(const GltfModel& model, const scenes::Scenario& scenario,
                            const std::string& gltf_path) {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::uint32_t> indices;
  for (const GltfPrimitive& p : model.primitives) {
    const auto base = static_cast<std::uint32_t>(positions.size());
    positions.insert(positions.end(), p.positions.begin(), p.positions.end());
    for (const std::uint32_t i : p.indices) indices.push_back(base + i);
  }
  auto mesh = std::make_shared<const scenes::TerrainMesh>(std::move(positions), std::move(indices));
  const std::string source = scenario.source_path.empty() ? "<scenario>" : scenario.source_path;
  if (mesh->triangle_count() == 0) {
    throw scenes::InputError(gltf_path +
                             ": world.ground.gltf: no triangle of the mesh faces up or down "
                             "(seen from above they are all edge-on), so it has no ground "
                             "height anywhere; a ground mesh needs a surface (glTF +Y is up)");
  }
  scenes::Terrain terrain = scenes::Terrain::FromMesh(std::move(mesh));
  const std::string p = scenes::CheckTagsOnTerrain(scenario.world.tags, terrain);
  if (!p.empty()) throw scenes::InputError(source + ": " + p);
  return terrain;
}

scenes::Terrain LoadGltfTerrain(const scenes::Scenario& scenario) {
  const std::string path = scenes::ResolveScenarioPath(scenario, scenario.world.ground.gltf);
  GltfModel model;
  try {
    model = LoadGltf(path);
  } catch (const std::exception& e) {
    const std::string source = scenario.source_path.empty() ? "<scenario>" : scenario.source_path;
    throw scenes::InputError(source + ": world.ground.gltf: " + e.what());
  }
  return GltfTerrain(model, scenario, path);
}

scenes::Terrain LoadScenarioTerrain(const scenes::Scenario& scenario) {
  if (scenario.world.ground.kind == scenes::GroundKind::kGltf) return LoadGltfTerrain(scenario);
  return scenes::LoadTerrain(scenario);
}

}  // namespace geoloc::renderer
