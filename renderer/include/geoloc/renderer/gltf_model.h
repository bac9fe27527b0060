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

// Throws geoloc::scenes::InputError, the message starting with the path and
// naming the element at fault (e.g. "accessors[3].count"), for anything
// wrong with the file: a file that is not a regular file or is over
// scenes::kMaxGltfBytes (the glTF itself, external buffers and images),
// an index, offset or count out of range, an accessor over 2^26 elements, a
// node reached twice (a cycle or a shared node: glTF gives a node at most
// one parent) or a hierarchy over 64 levels, more than 2^20 nodes or
// primitives, 2^24 vertices or 2^26 indices in all, an image over the
// limits of image_io.h (checked on its header, before decoding), an image
// that is not PNG or JPEG, an unimplemented required extension (we
// implement none), a non-triangle primitive or a sparse accessor.
GltfModel LoadGltf(const std::string& path);

}  // namespace geoloc::renderer
