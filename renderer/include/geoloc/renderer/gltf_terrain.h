#pragma once
// The terrain of a glTF ground (world.ground.kind: gltf): the highest
// surface of its triangles as the scenario's height function
// (scenes/terrain_mesh.h), with the tags checked on it as on a heightmap
// (scenes::CheckTagsOnTerrain; a mesh gets no pads: it is drawn as it is).
// The glTF reader is the renderer's, so this lives here; the command line's
// image module hands it to the synthetic core (harness/imaging_module.h).
#include "geoloc/renderer/gltf_model.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/terrain.h"

namespace geoloc::renderer {

// The terrain of `model`, the scenario's world.ground.gltf as LoadGltf read
// it (its positions are NED already). Throws scenes::InputError naming the
// scenario file and the tag that does not sit on it, or the glTF file when
// it has no triangle seen from above.
scenes::Terrain GltfTerrain(const GltfModel& model, const scenes::Scenario& scenario,
                            const std::string& gltf_path);

// Reads world.ground.gltf (relative to the scenario file) and returns
// GltfTerrain of it. Throws scenes::InputError.
scenes::Terrain LoadGltfTerrain(const scenes::Scenario& scenario);

// The scenario's terrain for every kind: LoadGltfTerrain for a glTF ground,
// scenes::LoadTerrain (heightmap_reader.h) for the others.
scenes::Terrain LoadScenarioTerrain(const scenes::Scenario& scenario);

}  // namespace geoloc::renderer
