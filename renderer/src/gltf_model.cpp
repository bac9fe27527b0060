#include "geoloc/renderer/gltf_model.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::renderer {
namespace {

using scenes::InputError;

// Bounds on what one glTF file may ask of us, each far above any real asset:
// without them a few hundred bytes of JSON could claim terabytes.
constexpr std::size_t kMaxAccessorElements = std::size_t{1} << 26;  // per accessor
constexpr std::size_t kMaxVertices = std::size_t{1} << 24;          // in all primitives together
constexpr std::size_t kMaxIndices = std::size_t{1} << 26;           // in all primitives together
constexpr std::size_t kMaxNodes = std::size_t{1} << 20;             // nodes in the file
constexpr std::size_t kMaxPrimitives = std::size_t{1} << 20;        // primitives drawn
constexpr int kMaxNodeDepth = 64;                                   // levels of the node hierarchy
constexpr std::uint64_t kMaxImagePixelsInAll = kMaxImagePixels;     // all images of the file
// Texture coordinates are scaled to texels and converted to int when
// sampled; 2^16 repeats of a 2^14-texel side stay within int.
constexpr double kMaxTexcoord = 65536.0;

std::string Index(const std::string& list, std::size_t i) {
  return list + "[" + std::to_string(i) + "]";
}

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

// ---------------------------------------------------------------------------
// Reading the file: tinygltf's file and image callbacks replaced by bounded
// ones. tinygltf's callbacks report failure as false and a string, so each
// catches our InputError, keeps the first one and returns false; ParseFile
// rethrows it once tinygltf returns.

struct LoadContext {
  std::string path;                        // the glTF file
  const tinygltf::Model* model = nullptr;  // being filled by tinygltf
  std::uint64_t image_pixels = 0;          // decoded so far, all images
  std::string error;                       // the first error a callback caught

  bool Caught(const std::string& message, std::string* err) {
    if (error.empty()) error = message;
    if (err) *err += message + "\n";
    return false;
  }
};

// Any name that exists (a FIFO or a device too) counts as found, so that
// ReadWholeFile below refuses it with the reason, not tinygltf's "not found".
bool FileExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

// URIs are taken literally: no ~ or $VAR expansion of names from the file.
std::string ExpandFilePath(const std::string& path, void*) { return path; }

bool ReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
  auto& ctx = *static_cast<LoadContext*>(user);
  const bool main = path == ctx.path;
  try {
    const std::string bytes = scenes::ReadInputFile(
        path, scenes::kMaxGltfBytes, main ? "glTF file" : "glTF buffer or image file");
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    return ctx.Caught(main ? e.what() : ctx.path + ": a file it names: " + e.what(), err);
  }
}

bool WriteWholeFile(std::string* err, const std::string& path, const std::vector<unsigned char>&,
                    void*) {
  if (err) *err += "the glTF loader does not write files (" + path + ")\n";
  return false;
}

// The format from the first bytes: glTF 2.0 images are PNG or JPEG.
std::string ImageFormat(const unsigned char* bytes, int size, const std::string& where) {
  const std::string format = ImageFormatOf(bytes, static_cast<std::size_t>(size));
  if (format.empty()) {
    throw InputError(where + ": the image is neither PNG nor JPEG (the formats of glTF 2.0); " +
                     "convert it to PNG");
  }
  return format;
}

// An image in a buffer view: tinygltf hands over the view's bytes without
// checking that they lie inside the buffer.
void CheckImageView(const LoadContext& ctx, const tinygltf::Image& image,
                    const std::string& where) {
  const tinygltf::Model& model = *ctx.model;
  const std::size_t v = static_cast<std::size_t>(image.bufferView);
  if (v >= model.bufferViews.size()) throw InputError(where + ": bufferView does not exist");
  const tinygltf::BufferView& view = model.bufferViews[v];
  std::size_t end = 0;
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size() ||
      __builtin_add_overflow(view.byteOffset, view.byteLength, &end) ||
      end > model.buffers[view.buffer].data.size() ||
      view.byteLength > static_cast<std::size_t>(INT32_MAX)) {
    throw InputError(where + ": " + Index("bufferViews", v) +
                     " (byteOffset + byteLength) runs past its buffer; fix the buffer view");
  }
}

// Decodes with OpenImageIO from memory, after checking the header.
void DecodeImage(LoadContext& ctx, tinygltf::Image* image, int index, const unsigned char* bytes,
                 int size) {
  std::string where = ctx.path + ": " + Index("images", static_cast<std::size_t>(index));
  if (!image->name.empty()) where += " '" + image->name + "'";
  if (!image->uri.empty()) where += " (" + image->uri + ")";
  if (image->bufferView >= 0) CheckImageView(ctx, *image, where);
  if (size <= 0) throw InputError(where + ": the image is empty; give a PNG or JPEG image");
  const std::string format = ImageFormat(bytes, size, where);
  OIIO::Filesystem::IOMemReader proxy(bytes, static_cast<std::size_t>(size));
  // Colour values as stored (stb_image's, tinygltf's default), not multiplied by alpha.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The plugin by name: OpenImageIO tries no other reader, and no file.
  auto in = OIIO::ImageInput::create(format);
  OIIO::ImageSpec spec;
  if (!in || !in->set_ioproxy(&proxy) || !in->open("image." + format, spec, config)) {
    throw InputError(where +
                     ": cannot decode the image: " + (in ? in->geterror() : OIIO::geterror()));
  }
  const std::size_t values =
      CheckImageHeader(where, spec.width, spec.height, spec.depth, spec.nchannels);
  ctx.image_pixels += static_cast<std::uint64_t>(spec.width) * spec.height;
  if (ctx.image_pixels > kMaxImagePixelsInAll) {
    throw InputError(where + ": the file's images total more than " +
                     std::to_string(kMaxImagePixelsInAll) + " (2^26) pixels; downscale them");
  }
  image->image.resize(values);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, image->image.data())) {
    throw InputError(where + ": cannot decode the image: " + in->geterror());
  }
  image->width = spec.width;
  image->height = spec.height;
  image->component = spec.nchannels;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
}

bool LoadImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
               const unsigned char* bytes, int size, void* user) {
  auto& ctx = *static_cast<LoadContext*>(user);
  try {
    DecodeImage(ctx, image, index, bytes, size);
    return true;
  } catch (const InputError& e) {
    return ctx.Caught(e.what(), err);
  }
}

std::uint32_t Le32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

// tinygltf checks the BIN chunk's length against the file without its
// 8-byte chunk header, and so may copy 8 bytes past the end.
void CheckGlbChunks(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 20) return;  // tinygltf refuses it
  const std::uint64_t size = std::min<std::uint64_t>(bytes.size(), Le32(bytes, 8));
  const std::uint64_t json_end = 20ull + Le32(bytes, 12);
  if (json_end + 8 > size) return;  // no BIN chunk, or tinygltf refuses it
  const std::uint64_t bin_end = json_end + 8 + Le32(bytes, json_end);
  if (bin_end > size) {
    throw InputError(path + ": the GLB's BIN chunk claims " + std::to_string(bin_end - json_end) +
                     " bytes with its header, past the end of the file (" + std::to_string(size) +
                     " bytes); the file is truncated or corrupt");
  }
}

bool RunTinyGltf(tinygltf::TinyGLTF& loader, tinygltf::Model& model, LoadContext& ctx,
                 std::string& err, std::string& warn) {
  const std::string& path = ctx.path;
  const bool binary = path.size() >= 4 && path.compare(path.size() - 4, 4, ".glb") == 0;
  if (!binary) return loader.LoadASCIIFromFile(&model, &err, &warn, path);
  const std::string bytes = scenes::ReadInputFile(path, scenes::kMaxGltfBytes, "glTF file");
  CheckGlbChunks(bytes, path);
  const std::size_t slash = path.find_last_of('/');
  return loader.LoadBinaryFromMemory(&model, &err, &warn,
                                     reinterpret_cast<const unsigned char*>(bytes.data()),
                                     static_cast<unsigned int>(bytes.size()),
                                     slash == std::string::npos ? "" : path.substr(0, slash));
}

// The extensions a file may require: we implement none, and a file that
// needs one would render wrongly (or not at all) without it.
void CheckRequiredExtensions(const tinygltf::Model& model, const std::string& path) {
  if (model.extensionsRequired.empty()) return;
  std::string names;
  for (const std::string& name : model.extensionsRequired)
    names += (names.empty() ? "" : ", ") + name;
  throw InputError(path + ": extensionsRequired names " + names +
                   ", which this renderer does not implement (it implements no glTF " +
                   "extensions); export the model without them");
}

tinygltf::Model ParseFile(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  LoadContext ctx;
  ctx.path = path;
  ctx.model = &model;
  loader.SetFsCallbacks({&FileExists, &ExpandFilePath, &ReadWholeFile, &WriteWholeFile, &ctx});
  loader.SetImageLoader(&LoadImage, &ctx);
  std::string err, warn;
  bool ok = false;
  try {
    ok = RunTinyGltf(loader, model, ctx, err, warn);
  } catch (const std::logic_error& e) {  // tinygltf's std::vector::at on malformed input
    throw InputError(path + ": malformed glTF (" + e.what() + ")");
  }
  if (!ctx.error.empty()) throw InputError(ctx.error);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw InputError(
        path + ": cannot load the glTF file: " + (err.empty() ? std::string("unreadable") : err));
  }
  CheckRequiredExtensions(model, path);
  if (model.nodes.size() > kMaxNodes) {
    throw InputError(path + ": nodes has " + std::to_string(model.nodes.size()) +
                     " nodes, over the limit of " + std::to_string(kMaxNodes) +
                     " (2^20); merge nodes");
  }
  return model;
}

// ---------------------------------------------------------------------------
// Interpreting the model: every index is checked before use and every size
// computed in checked arithmetic.

// One accessor's elements, located and checked.
struct AccessorView {
  const unsigned char* data = nullptr;  // first element
  std::size_t stride = 0;               // bytes from one element to the next
  std::size_t count = 0;
  int components = 0;
  int component_size = 0;
  int component_type = 0;
  bool normalized = false;
};

// What an accessor is for, which fixes its allowed component types.
enum class Use { kPosition, kTexcoord, kIndex };

class Reader {
 public:
  Reader(const tinygltf::Model& model, const std::string& path) : model_(model), path_(path) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw InputError(path_ + ": malformed glTF: " + field + " " + what);
  }

  // list[index] (the file's `list_name`), or an error naming `field`, where
  // the index was given.
  template <typename T>
  const T& At(const std::vector<T>& list, const char* list_name, int index,
              const std::string& field) const {
    if (index < 0 || static_cast<std::size_t>(index) >= list.size()) {
      const std::string n = std::to_string(list.size());
      Fail(field,
           "= " + std::to_string(index) + " names no entry: " + list_name +
               (list.empty() ? " is empty" : " has " + n + "; give an index in [0, " + n + ")"));
    }
    return list[static_cast<std::size_t>(index)];
  }

  // The accessor `index` (named in `field`) with `want_components` components.
  AccessorView View(int index, int want_components, Use use, const std::string& field) const {
    const tinygltf::Accessor& acc = At(model_.accessors, "accessors", index, field);
    const std::string name = Index("accessors", static_cast<std::size_t>(index));
    CheckAccessor(acc, name, want_components, use);
    AccessorView v;
    v.components = want_components;
    v.component_size = tinygltf::GetComponentSizeInBytes(acc.componentType);
    v.component_type = acc.componentType;
    v.normalized = acc.normalized;
    v.count = acc.count;
    if (acc.count > kMaxAccessorElements) {
      Fail(name + ".count", "is " + std::to_string(acc.count) + ", over the limit of " +
                                std::to_string(kMaxAccessorElements) +
                                " (2^26) elements per accessor; split the mesh");
    }
    Locate(acc, name, v);
    return v;
  }

  // f(i, values) for each element i of the view (values: its components).
  template <typename F>
  void ForEach(const AccessorView& v, F&& f) const {
    double values[4];
    for (std::size_t i = 0; i < v.count; ++i) {
      const unsigned char* p = v.data + v.stride * i;
      for (int c = 0; c < v.components; ++c) {
        values[c] = Component(p + c * v.component_size, v.component_type, v.normalized);
      }
      f(i, values);
    }
  }

 private:
  void CheckAccessor(const tinygltf::Accessor& acc, const std::string& name, int want_components,
                     Use use) const {
    if (acc.sparse.isSparse) {
      Fail(name + ".sparse", "is not supported; store the accessor's values densely");
    }
    const int components = tinygltf::GetNumComponentsInType(acc.type);
    if (components != want_components) {
      Fail(name + ".type", "has " + std::to_string(components) + " components, expected " +
                               std::to_string(want_components));
    }
    const int t = acc.componentType;
    const bool ok = use == Use::kPosition ? t == TINYGLTF_COMPONENT_TYPE_FLOAT
                    : use == Use::kIndex
                        ? t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                              t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                              t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT
                        : t == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                              (acc.normalized && (t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                                  t == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT));
    if (!ok) {
      Fail(name + ".componentType",
           "= " + std::to_string(t) +
               " is not allowed here (glTF 2.0: POSITION float, TEXCOORD float or normalized "
               "unsigned byte/short, indices unsigned byte/short/int)");
    }
  }

  // The accessor's bytes within its buffer view, and the view within its buffer.
  void Locate(const tinygltf::Accessor& acc, const std::string& name, AccessorView& v) const {
    const tinygltf::BufferView& view =
        At(model_.bufferViews, "bufferViews", acc.bufferView, name + ".bufferView");
    const std::string vname = Index("bufferViews", static_cast<std::size_t>(acc.bufferView));
    const tinygltf::Buffer& buffer = At(model_.buffers, "buffers", view.buffer, vname + ".buffer");
    std::size_t view_end = 0;
    if (__builtin_add_overflow(view.byteOffset, view.byteLength, &view_end) ||
        view_end > buffer.data.size()) {
      Fail(vname + ".byteLength", "= " + std::to_string(view.byteLength) + " from byteOffset " +
                                      std::to_string(view.byteOffset) + " runs past its buffer (" +
                                      std::to_string(buffer.data.size()) +
                                      " bytes); fix the buffer view's range");
    }
    const std::size_t element = static_cast<std::size_t>(v.component_size) * v.components;
    v.stride = view.byteStride ? view.byteStride : element;
    if (v.stride < element) {
      Fail(vname + ".byteStride", "= " + std::to_string(v.stride) + " bytes is less than " + name +
                                      "'s element of " + std::to_string(element) +
                                      " bytes; give a stride of at least the element size");
    }
    v.data = buffer.data.data() + view.byteOffset + std::min(acc.byteOffset, view.byteLength);
    if (v.count == 0) return;
    std::size_t end = 0;  // acc.byteOffset + stride * (count - 1) + element
    if (__builtin_mul_overflow(v.stride, v.count - 1, &end) ||
        __builtin_add_overflow(end, element, &end) ||
        __builtin_add_overflow(end, acc.byteOffset, &end) || end > view.byteLength) {
      Fail(name + ".count", "= " + std::to_string(v.count) + " elements from byteOffset " +
                                std::to_string(acc.byteOffset) + " at a stride of " +
                                std::to_string(v.stride) + " bytes run past " + vname + " (" +
                                std::to_string(view.byteLength) +
                                " bytes); fix the accessor's count or offset");
    }
  }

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

std::shared_ptr<const MipTexture> TextureFromImage(const tinygltf::Image& image, int index,
                                                   const std::string& path) {
  const int n = image.component;
  if (image.width <= 0 || image.height <= 0 || image.bits != 8 || n < 1 || n > 4 ||
      image.image.size() != static_cast<size_t>(image.width) * image.height * n) {
    throw InputError(path + ": " + Index("images", static_cast<std::size_t>(index)) + " '" +
                     image.uri + "' is missing or could not be decoded; give a PNG or JPEG image");
  }
  std::vector<Rgb> texels(static_cast<size_t>(image.width) * image.height);
  for (size_t i = 0; i < texels.size(); ++i) {
    const unsigned char* p = &image.image[i * n];
    const auto lin = [](unsigned char c) { return SrgbToLinear(c / 255.0f); };
    texels[i] = n >= 3 ? Rgb(lin(p[0]), lin(p[1]), lin(p[2])) : Rgb(lin(p[0]));
  }
  return std::make_shared<MipTexture>(image.width, image.height, std::move(texels),
                                      TextureWrap::kRepeat);
}

// The default scene's node hierarchy flattened into primitives, each node
// visited at most once.
class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const std::string& path)
      : model_(model),
        path_(path),
        reader_(model, path),
        visited_(model.nodes.size(), 0),
        texture_of_image_(model.images.size(), -1) {}

  GltfModel Build() {
    for (const auto& [node, field] : Roots()) Visit(node, field, Eigen::Matrix4d::Identity(), 0);
    if (out_.primitives.empty()) reader_.Fail("the scene", "has no triangle meshes");
    return std::move(out_);
  }

 private:
  // The default scene's nodes; without scenes, every node that is no node's child.
  std::vector<std::pair<int, std::string>> Roots() const {
    std::vector<std::pair<int, std::string>> roots;
    if (model_.defaultScene >= 0 || !model_.scenes.empty()) {
      const int s = std::max(model_.defaultScene, 0);
      const std::string name = Index("scenes", static_cast<std::size_t>(s));
      const tinygltf::Scene& scene = reader_.At(model_.scenes, "scenes", s, "scene");
      for (std::size_t i = 0; i < scene.nodes.size(); ++i) {
        roots.emplace_back(scene.nodes[i], Index(name + ".nodes", i));
      }
      return roots;
    }
    std::vector<char> is_child(model_.nodes.size(), 0);
    for (std::size_t n = 0; n < model_.nodes.size(); ++n) {
      const std::vector<int>& children = model_.nodes[n].children;
      for (std::size_t c = 0; c < children.size(); ++c) {
        reader_.At(model_.nodes, "nodes", children[c], Index(Index("nodes", n) + ".children", c));
        is_child[static_cast<std::size_t>(children[c])] = 1;
      }
    }
    for (std::size_t n = 0; n < model_.nodes.size(); ++n) {
      if (!is_child[n]) roots.emplace_back(static_cast<int>(n), "nodes");
    }
    return roots;
  }

  void Visit(int index, const std::string& field, const Eigen::Matrix4d& parent, int depth) {
    const tinygltf::Node& node = reader_.At(model_.nodes, "nodes", index, field);
    const std::string name = Index("nodes", static_cast<std::size_t>(index));
    if (visited_[static_cast<std::size_t>(index)]) {
      reader_.Fail(name, "is reached a second time (from " + field +
                             "): a glTF node has at most one parent and the hierarchy has no "
                             "cycles; list each node once");
    }
    visited_[static_cast<std::size_t>(index)] = 1;
    if (depth >= kMaxNodeDepth) {
      reader_.Fail(name, "is " + std::to_string(depth) + " levels deep, over the limit of " +
                             std::to_string(kMaxNodeDepth) + " levels; flatten the hierarchy");
    }
    const Eigen::Matrix4d m = parent * NodeMatrix(node);
    if (node.mesh >= 0) {
      const tinygltf::Mesh& mesh = reader_.At(model_.meshes, "meshes", node.mesh, name + ".mesh");
      const std::string mesh_name = Index("meshes", static_cast<std::size_t>(node.mesh));
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
        AddPrimitive(mesh.primitives[p], Index(mesh_name + ".primitives", p), m);
      }
    }
    for (std::size_t c = 0; c < node.children.size(); ++c) {
      Visit(node.children[c], Index(name + ".children", c), m, depth + 1);
    }
  }

  void AddPrimitive(const tinygltf::Primitive& prim, const std::string& name,
                    const Eigen::Matrix4d& m) {
    if (out_.primitives.size() >= kMaxPrimitives) {
      reader_.Fail(name, "is past the limit of " + std::to_string(kMaxPrimitives) +
                             " (2^20) primitives drawn; merge meshes");
    }
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
      reader_.Fail(name + ".mode", "= " + std::to_string(prim.mode) +
                                       ": only triangle primitives (mode 4) are supported");
    }
    GltfPrimitive p;
    ReadPositions(prim, name, m, p);
    ReadTexcoords(prim, name, p);
    ReadIndices(prim, name, p);
    if (prim.material >= 0) ReadMaterial(prim.material, name + ".material", p);
    out_.primitives.push_back(std::move(p));
  }

  void ReadPositions(const tinygltf::Primitive& prim, const std::string& name,
                     const Eigen::Matrix4d& m, GltfPrimitive& p) {
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) reader_.Fail(name, "has no POSITION attribute");
    const std::string field = name + ".attributes.POSITION";
    const AccessorView v = reader_.View(pos->second, 3, Use::kPosition, field);
    if (v.count > kMaxVertices - vertices_) {
      reader_.Fail(field, "takes the vertices past the limit of " + std::to_string(kMaxVertices) +
                              " (2^24) in all primitives; simplify the model");
    }
    vertices_ += v.count;
    const Eigen::Matrix3d ned_from_gltf = NedFromGltf();
    p.positions.reserve(v.count);
    reader_.ForEach(v, [&](size_t i, const double* x) {
      const Eigen::Vector4d q = m * Eigen::Vector4d(x[0], x[1], x[2], 1.0);
      if (!q.allFinite()) {
        reader_.Fail(field, "element " + std::to_string(i) +
                                " is not finite after the node transforms; fix the vertex or "
                                "the nodes' matrices");
      }
      p.positions.push_back(ned_from_gltf * q.head<3>());
    });
  }

  void ReadTexcoords(const tinygltf::Primitive& prim, const std::string& name, GltfPrimitive& p) {
    p.uvs.assign(p.positions.size(), Eigen::Vector2f::Zero());
    const auto uv = prim.attributes.find("TEXCOORD_0");
    if (uv == prim.attributes.end()) return;
    const std::string field = name + ".attributes.TEXCOORD_0";
    const AccessorView v = reader_.View(uv->second, 2, Use::kTexcoord, field);
    if (v.count != p.positions.size()) {
      reader_.Fail(field, "has " + std::to_string(v.count) + " elements but POSITION has " +
                              std::to_string(p.positions.size()) + "; give one per vertex");
    }
    reader_.ForEach(v, [&](size_t i, const double* t) {
      if (!(std::abs(t[0]) <= kMaxTexcoord && std::abs(t[1]) <= kMaxTexcoord)) {
        reader_.Fail(field, "element " + std::to_string(i) + " is not finite or over " +
                                std::to_string(static_cast<int>(kMaxTexcoord)) +
                                " (2^16) in magnitude; fix the texture coordinates");
      }
      p.uvs[i] = Eigen::Vector2f(static_cast<float>(t[0]), static_cast<float>(t[1]));
    });
  }

  void ReadIndices(const tinygltf::Primitive& prim, const std::string& name, GltfPrimitive& p) {
    const std::string field = name + ".indices";
    AccessorView v;
    if (prim.indices >= 0) v = reader_.View(prim.indices, 1, Use::kIndex, field);
    const std::size_t count = prim.indices >= 0 ? v.count : p.positions.size();
    if (count > kMaxIndices - indices_) {
      reader_.Fail(field, "takes the indices past the limit of " + std::to_string(kMaxIndices) +
                              " (2^26) in all primitives; simplify the model");
    }
    indices_ += count;
    if (count % 3 != 0) {
      reader_.Fail(
          field, "gives " + std::to_string(count) + " indices, not a multiple of 3 for triangles");
    }
    p.indices.reserve(count);
    if (prim.indices < 0) {
      for (size_t i = 0; i < count; ++i) p.indices.push_back(static_cast<std::uint32_t>(i));
      return;
    }
    reader_.ForEach(v, [&](size_t i, const double* x) {
      const auto index = static_cast<std::uint32_t>(x[0]);  // an unsigned integer type
      if (index >= p.positions.size()) {
        reader_.Fail(field, "element " + std::to_string(i) + " = " + std::to_string(index) +
                                " points past the " + std::to_string(p.positions.size()) +
                                " vertices");
      }
      p.indices.push_back(index);
    });
  }

  void ReadMaterial(int material, const std::string& field, GltfPrimitive& p) {
    const tinygltf::PbrMetallicRoughness& pbr =
        reader_.At(model_.materials, "materials", material, field).pbrMetallicRoughness;
    if (pbr.baseColorFactor.size() >= 3) {
      p.base_color = Rgb(static_cast<float>(pbr.baseColorFactor[0]),
                         static_cast<float>(pbr.baseColorFactor[1]),
                         static_cast<float>(pbr.baseColorFactor[2]));
    }
    const int tex = pbr.baseColorTexture.index;
    if (tex < 0) return;
    const std::string mname = Index("materials", static_cast<std::size_t>(material));
    // An offset, scale or rotation of the texture coordinates that we would
    // silently drop: the texture would land in the wrong place. Not in
    // extensionsRequired when the exporter also wrote plain coordinates,
    // so it is looked for where it is used.
    if (pbr.baseColorTexture.extensions.count("KHR_texture_transform") > 0) {
      throw InputError(path_ + ": " + mname +
                       ".pbrMetallicRoughness.baseColorTexture uses KHR_texture_transform (an "
                       "offset, scale or rotation of its texture "
                       "coordinates), which this renderer does not implement; bake the "
                       "transform into TEXCOORD_0 and export the model without it");
    }
    const int image = reader_
                          .At(model_.textures, "textures", tex,
                              mname + ".pbrMetallicRoughness.baseColorTexture.index")
                          .source;
    reader_.At(model_.images, "images", image,
               Index("textures", static_cast<std::size_t>(tex)) + ".source");
    int& slot = texture_of_image_[static_cast<std::size_t>(image)];
    if (slot < 0) {
      slot = static_cast<int>(out_.textures.size());
      out_.textures.push_back(
          TextureFromImage(model_.images[static_cast<std::size_t>(image)], image, path_));
    }
    p.texture = slot;
  }

  const tinygltf::Model& model_;
  const std::string& path_;
  Reader reader_;
  std::vector<char> visited_;  // per node
  std::vector<int> texture_of_image_;
  std::size_t vertices_ = 0;  // read so far, all primitives
  std::size_t indices_ = 0;
  GltfModel out_;
};

}  // namespace

GltfModel LoadGltf(const std::string& path) {
  const tinygltf::Model model = ParseFile(path);
  return SceneBuilder(model, path).Build();
}

}  // namespace geoloc::renderer
