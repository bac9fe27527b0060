#include "geoloc/renderer/gltf_model.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cstring>
#include <functional>
#include <stdexcept>

namespace geoloc::renderer {
namespace {

// glTF axes -> NED axes: (north, east, down) = (-z, x, -y).
Eigen::Matrix3d NedFromGltf() {
  Eigen::Matrix3d m;
  m << 0, 0, -1,  //
      1, 0, 0,    //
      0, -1, 0;
  return m;
}

Eigen::Matrix4d NodeMatrix(const tinygltf::Node& node) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (node.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) m(r, c) = node.matrix[c * 4 + r];  // column-major
    }
    return m;
  }
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  if (node.translation.size() == 3) {
    a.translate(Eigen::Vector3d(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (node.rotation.size() == 4) {  // x, y, z, w
    a.rotate(
        Eigen::Quaterniond(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]));
  }
  if (node.scale.size() == 3) {
    a.scale(Eigen::Vector3d(node.scale[0], node.scale[1], node.scale[2]));
  }
  return a.matrix();
}

class Reader {
 public:
  Reader(const tinygltf::Model& model, const std::string& path) : model_(model), path_(path) {}

  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("malformed glTF " + path_ + ": " + what);
  }

  // Element i of an accessor as doubles (component count n).
  template <typename F>
  void ForEach(int accessor_index, int want_components, F&& f) const {
    if (accessor_index < 0 || accessor_index >= static_cast<int>(model_.accessors.size())) {
      Fail("accessor " + std::to_string(accessor_index) + " does not exist");
    }
    const tinygltf::Accessor& acc = model_.accessors[accessor_index];
    const int components = tinygltf::GetNumComponentsInType(acc.type);
    if (components != want_components) {
      Fail("accessor " + std::to_string(accessor_index) + " has " + std::to_string(components) +
           " components, expected " + std::to_string(want_components));
    }
    if (acc.bufferView < 0 || acc.bufferView >= static_cast<int>(model_.bufferViews.size())) {
      Fail("accessor " + std::to_string(accessor_index) + " has no buffer view");
    }
    const tinygltf::BufferView& view = model_.bufferViews[acc.bufferView];
    if (view.buffer < 0 || view.buffer >= static_cast<int>(model_.buffers.size())) {
      Fail("buffer view " + std::to_string(acc.bufferView) + " names no buffer");
    }
    const tinygltf::Buffer& buffer = model_.buffers[view.buffer];
    const int component_size = tinygltf::GetComponentSizeInBytes(acc.componentType);
    if (component_size <= 0) Fail("accessor " + std::to_string(accessor_index) + ": bad type");
    const size_t stride = view.byteStride ? view.byteStride : component_size * components;
    const size_t start = view.byteOffset + acc.byteOffset;
    if (acc.count > 0 &&
        (start + stride * (acc.count - 1) + component_size * components > buffer.data.size() ||
         start + stride * (acc.count - 1) + component_size * components >
             view.byteOffset + view.byteLength)) {
      Fail("accessor " + std::to_string(accessor_index) + " runs past its buffer");
    }
    double values[4];
    for (size_t i = 0; i < acc.count; ++i) {
      const unsigned char* p = buffer.data.data() + start + stride * i;
      for (int c = 0; c < components; ++c) {
        values[c] = Component(p + c * component_size, acc.componentType, acc.normalized);
      }
      f(i, values);
    }
  }

  size_t Count(int accessor_index) const { return model_.accessors[accessor_index].count; }

 private:
  static double Component(const unsigned char* p, int type, bool normalized) {
    switch (type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: {
        float f;
        std::memcpy(&f, p, 4);
        return f;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return normalized ? p[0] / 255.0 : p[0];
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t s;
        std::memcpy(&s, p, 2);
        return normalized ? s / 65535.0 : s;
      }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
        std::uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
      }
      default:
        return 0.0;
    }
  }

  const tinygltf::Model& model_;
  std::string path_;
};

std::shared_ptr<const MipTexture> TextureFromImage(const tinygltf::Image& image,
                                                   const std::string& path) {
  if (image.width <= 0 || image.height <= 0 || image.image.empty() || image.bits != 8) {
    throw std::runtime_error("malformed glTF " + path + ": image '" + image.uri +
                             "' is missing or not 8-bit");
  }
  const int n = image.component;
  std::vector<Rgb> texels(static_cast<size_t>(image.width) * image.height);
  for (size_t i = 0; i < texels.size(); ++i) {
    const unsigned char* p = &image.image[i * n];
    const auto lin = [](unsigned char c) { return SrgbToLinear(c / 255.0f); };
    texels[i] = n >= 3 ? Rgb(lin(p[0]), lin(p[1]), lin(p[2])) : Rgb(lin(p[0]));
  }
  return std::make_shared<MipTexture>(image.width, image.height, std::move(texels),
                                      TextureWrap::kRepeat);
}

}  // namespace

GltfModel LoadGltf(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw std::runtime_error("cannot load the glTF file " + path + ": " +
                             (err.empty() ? std::string("unreadable") : err));
  }
  const Reader reader(model, path);
  GltfModel out;
  std::vector<int> texture_of_image(model.images.size(), -1);
  const Eigen::Matrix3d ned_from_gltf = NedFromGltf();

  std::function<void(int, const Eigen::Matrix4d&, int)> visit =
      [&](int node_index, const Eigen::Matrix4d& parent, int depth) {
        if (node_index < 0 || node_index >= static_cast<int>(model.nodes.size()) || depth > 64) {
          reader.Fail("node " + std::to_string(node_index) + " does not exist (or a cycle)");
        }
        const tinygltf::Node& node = model.nodes[node_index];
        const Eigen::Matrix4d m = parent * NodeMatrix(node);
        if (node.mesh >= 0) {
          if (node.mesh >= static_cast<int>(model.meshes.size())) {
            reader.Fail("mesh " + std::to_string(node.mesh) + " does not exist");
          }
          for (const tinygltf::Primitive& prim : model.meshes[node.mesh].primitives) {
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
              reader.Fail("only triangle primitives are supported (mode " +
                          std::to_string(prim.mode) + ")");
            }
            const auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) reader.Fail("a primitive has no POSITION");
            GltfPrimitive p;
            reader.ForEach(pos->second, 3, [&](size_t, const double* v) {
              const Eigen::Vector4d q = m * Eigen::Vector4d(v[0], v[1], v[2], 1.0);
              p.positions.push_back(ned_from_gltf * q.head<3>());
            });
            p.uvs.assign(p.positions.size(), Eigen::Vector2f::Zero());
            const auto uv = prim.attributes.find("TEXCOORD_0");
            if (uv != prim.attributes.end()) {
              if (reader.Count(uv->second) != p.positions.size()) {
                reader.Fail("TEXCOORD_0 and POSITION counts differ");
              }
              reader.ForEach(uv->second, 2, [&](size_t i, const double* v) {
                p.uvs[i] = Eigen::Vector2f(static_cast<float>(v[0]), static_cast<float>(v[1]));
              });
            }
            if (prim.indices >= 0) {
              reader.ForEach(prim.indices, 1, [&](size_t, const double* v) {
                p.indices.push_back(static_cast<std::uint32_t>(v[0]));
              });
            } else {
              for (size_t i = 0; i < p.positions.size(); ++i) {
                p.indices.push_back(static_cast<std::uint32_t>(i));
              }
            }
            if (p.indices.size() % 3 != 0)
              reader.Fail("a triangle primitive's index count is not 3n");
            for (std::uint32_t i : p.indices) {
              if (i >= p.positions.size()) reader.Fail("an index points past the vertices");
            }
            if (prim.material >= 0 && prim.material < static_cast<int>(model.materials.size())) {
              const tinygltf::PbrMetallicRoughness& pbr =
                  model.materials[prim.material].pbrMetallicRoughness;
              if (pbr.baseColorFactor.size() >= 3) {
                p.base_color = Rgb(static_cast<float>(pbr.baseColorFactor[0]),
                                   static_cast<float>(pbr.baseColorFactor[1]),
                                   static_cast<float>(pbr.baseColorFactor[2]));
              }
              const int tex = pbr.baseColorTexture.index;
              if (tex >= 0) {
                if (tex >= static_cast<int>(model.textures.size())) {
                  reader.Fail("texture " + std::to_string(tex) + " does not exist");
                }
                const int image = model.textures[tex].source;
                if (image < 0 || image >= static_cast<int>(model.images.size())) {
                  reader.Fail("texture " + std::to_string(tex) + " has no image");
                }
                if (texture_of_image[image] < 0) {
                  texture_of_image[image] = static_cast<int>(out.textures.size());
                  out.textures.push_back(TextureFromImage(model.images[image], path));
                }
                p.texture = texture_of_image[image];
              }
            }
            out.primitives.push_back(std::move(p));
          }
        }
        for (int child : node.children) visit(child, m, depth + 1);
      };

  std::vector<int> roots;
  if (model.defaultScene >= 0 && model.defaultScene < static_cast<int>(model.scenes.size())) {
    roots = model.scenes[model.defaultScene].nodes;
  } else if (!model.scenes.empty()) {
    roots = model.scenes[0].nodes;
  } else {
    for (size_t i = 0; i < model.nodes.size(); ++i) roots.push_back(static_cast<int>(i));
  }
  for (int r : roots) visit(r, Eigen::Matrix4d::Identity(), 0);
  if (out.primitives.empty()) reader.Fail("no triangle meshes in its scene");
  return out;
}

}  // namespace geoloc::renderer
