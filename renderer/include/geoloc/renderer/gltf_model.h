#pragma once
// glTF 2.0 geometry read with tinygltf: the triangles of the default scene's
// meshes with their node transforms applied, converted at load from glTF's
// axes (+Y up, +Z front, right-handed, metres) to NED axes:
//   (north, east, down) = (-z, x, -y).
// Materials: the base colour factor and base colour texture (TEXCOORD_0).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geoloc/renderer/texture.h"

namespace geoloc::renderer {

struct GltfPrimitive {
  std::vector<Eigen::Vector3d> positions;  // model frame with NED axes, metres
  std::vector<Eigen::Vector2f> uvs;        // TEXCOORD_0 (zeros when absent)
  std::vector<std::uint32_t> indices;      // triangles, 3 per face
  Rgb base_color{1.0f};                    // linear base colour factor
  int texture = -1;                        // index into GltfModel::textures, -1 = none
};

struct GltfModel {
  std::vector<GltfPrimitive> primitives;
  std::vector<std::shared_ptr<const MipTexture>> textures;
};

// Throws std::runtime_error naming the file and what is wrong (tinygltf's
// message for malformed files, missing images, unsupported primitives).
GltfModel LoadGltf(const std::string& path);

}  // namespace geoloc::renderer
