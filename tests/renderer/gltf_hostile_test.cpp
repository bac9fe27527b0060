// Hostile glTF files: each one is refused at once with an InputError whose
// message names the file and the element at fault, never a crash, a hang or
// a huge allocation. The inputs are built here, in a temporary directory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geoloc/renderer/gltf_model.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc_test/png_bytes.h"

namespace geoloc::renderer {
namespace {

using nlohmann::json;
using test::Base64;
using test::Bytes;
using test::PngClaiming;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string TempDir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("geoloc_gltf_hostile_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

void WriteFile(const std::string& path, const Bytes& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

Bytes ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

template <typename T>
void Append(Bytes& out, const std::vector<T>& values) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
  out.insert(out.end(), p, p + values.size() * sizeof(T));
}

Bytes RealPng(const std::string& dir, const ImageU8& image) {
  WritePng(dir + "/real.png", image);
  return ReadFile(dir + "/real.png");
}

// One textured triangle: accessors 0 POSITION, 1 TEXCOORD_0, 2 indices, in
// buffer views 0, 1, 2 of a data: buffer.
json Triangle(const std::vector<float>& positions = {0, 0, 0, 1, 0, 0, 0, 1, 0}) {
  Bytes buffer;
  Append(buffer, positions);
  Append(buffer, std::vector<float>{0, 0, 1, 0, 0, 1});
  Append(buffer, std::vector<std::uint16_t>{0, 1, 2, 0});
  json g;
  g["asset"] = {{"version", "2.0"}};
  g["scene"] = 0;
  g["scenes"] = json::array({{{"nodes", {0}}}});
  g["nodes"] = json::array({{{"mesh", 0}}});
  g["meshes"] = json::array(
      {{{"primitives",
         json::array({{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}}})}}});
  g["buffers"] = json::array({{{"byteLength", buffer.size()},
                               {"uri", "data:application/octet-stream;base64," + Base64(buffer)}}});
  g["bufferViews"] = json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                                  {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 24}},
                                  {{"buffer", 0}, {"byteOffset", 60}, {"byteLength", 6}}});
  g["accessors"] =
      json::array({{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}},
                   {{"bufferView", 1}, {"componentType", 5126}, {"count", 3}, {"type", "VEC2"}},
                   {{"bufferView", 2}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}}});
  return g;
}

// The triangle with a base colour texture from a data: image.
json Textured(const Bytes& png) {
  json g = Triangle();
  g["meshes"][0]["primitives"][0]["material"] = 0;
  g["materials"] =
      json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
  g["textures"] = json::array({{{"source", 0}}});
  g["images"] = json::array({{{"name", "bomb"}, {"uri", "data:image/png;base64," + Base64(png)}}});
  return g;
}

std::string Write(const std::string& name, const json& g) {
  const std::string path = TempDir() + "/" + name;
  std::ofstream(path) << g.dump();
  return path;
}

// The InputError's message, failing the test for anything else or none;
// the load must also end at once (its bound hit, not a timeout).
std::string ErrorOf(const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    LoadGltf(path);
    ADD_FAILURE() << path << " loaded";
  } catch (const scenes::InputError& e) {
    message = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_THAT(message, StartsWith(path));
  return message;
}

std::string ErrorOf(const json& g) { return ErrorOf(Write("model.gltf", g)); }

TEST(GltfHostile, TheTestTriangleLoads) {
  const GltfModel m = LoadGltf(Write("triangle.gltf", Triangle()));
  ASSERT_EQ(m.primitives.size(), 1u);
  EXPECT_EQ(m.primitives[0].indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_FLOAT_EQ(m.primitives[0].uvs[1].x(), 1.0f);
}

TEST(GltfHostile, HugeAccessorCountIsRefusedNotWrapped) {
  json g = Triangle();
  // 12 * (count - 1) + 12 wraps around 2^64 to 8: the old check passed it.
  g["accessors"][0]["count"] = 0x1555555555555556ull;
  const std::string e = ErrorOf(g);
  EXPECT_THAT(e, HasSubstr("accessors[0].count"));
  EXPECT_THAT(e, HasSubstr("67108864 (2^26) elements per accessor"));
}

TEST(GltfHostile, AccessorPastItsBufferView) {
  json g = Triangle();
  g["accessors"][0]["count"] = 4;
  EXPECT_THAT(ErrorOf(g), HasSubstr("accessors[0].count = 4 elements"));
  g = Triangle();
  g["accessors"][1]["byteOffset"] = 0xfffffffffffffff0ull;
  EXPECT_THAT(ErrorOf(g), HasSubstr("accessors[1].count"));
}

TEST(GltfHostile, BufferViewPastItsBuffer) {
  json g = Triangle();
  g["bufferViews"][0]["byteLength"] = 1000;
  EXPECT_THAT(ErrorOf(g), HasSubstr("bufferViews[0].byteLength = 1000"));
  g = Triangle();
  g["bufferViews"][0]["byteOffset"] = 0xffffffffffffffffull;
  EXPECT_THAT(ErrorOf(g), HasSubstr("bufferViews[0].byteLength"));
}

TEST(GltfHostile, StrideBelowTheElementSize) {
  json g = Triangle();
  g["bufferViews"][0]["byteStride"] = 4;
  EXPECT_THAT(ErrorOf(g), HasSubstr("bufferViews[0].byteStride = 4"));
}

TEST(GltfHostile, EveryIndexIsChecked) {
  const std::vector<std::pair<std::function<void(json&)>, std::string>> cases = {
      {[](json& g) { g["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = 7; },
       "meshes[0].primitives[0].attributes.TEXCOORD_0 = 7 names no entry: accessors has 3"},
      {[](json& g) { g["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 3; },
       "attributes.POSITION = 3"},
      {[](json& g) { g["meshes"][0]["primitives"][0]["indices"] = 99; }, "indices"},
      {[](json& g) { g["accessors"][1]["bufferView"] = 5; }, "accessors[1].bufferView = 5"},
      {[](json& g) { g["bufferViews"][1]["buffer"] = 2; }, "bufferViews[1].buffer = 2"},
      {[](json& g) { g["meshes"][0]["primitives"][0]["material"] = 5; },
       "primitives[0].material = 5"},
      {[](json& g) { g["nodes"][0]["mesh"] = 3; }, "nodes[0].mesh = 3"},
      {[](json& g) { g["nodes"][0]["children"] = {9}; }, "nodes[0].children[0] = 9"},
      {[](json& g) {
         g["scenes"][0]["nodes"] = {0, -2};
       },
       "scenes[0].nodes[1] = -2"},
      {[](json& g) { g["scene"] = 4; }, "scene = 4"},
      {[](json& g) {
         g["meshes"][0]["primitives"][0]["material"] = 0;
         g["materials"] =
             json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 2}}}}}}});
       },
       "materials[0].pbrMetallicRoughness.baseColorTexture.index = 2"},
      {[](json& g) {
         g["meshes"][0]["primitives"][0]["material"] = 0;
         g["materials"] =
             json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}});
         g["textures"] = json::array({{{"source", 3}}});
       },
       "textures[0].source = 3"},
  };
  for (const auto& [mutate, field] : cases) {
    SCOPED_TRACE(field);
    json g = Triangle();
    mutate(g);
    EXPECT_THAT(ErrorOf(g), HasSubstr(field));
  }
}

TEST(GltfHostile, WrongComponentTypesAndSparseAccessors) {
  json g = Triangle();
  g["accessors"][2]["componentType"] = 5126;  // float indices
  g["accessors"][2]["type"] = "SCALAR";
  EXPECT_THAT(ErrorOf(g), HasSubstr("accessors[2].componentType = 5126"));
  g = Triangle();
  g["accessors"][0]["sparse"] = {{"count", 1},
                                 {"indices", {{"bufferView", 2}, {"componentType", 5123}}},
                                 {"values", {{"bufferView", 0}}}};
  EXPECT_THAT(ErrorOf(g), HasSubstr("accessors[0].sparse"));
}

TEST(GltfHostile, NonFiniteVerticesAndHugeTexcoords) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(ErrorOf(Triangle({0, 0, 0, nan, 0, 0, 0, 1, 0})),
              HasSubstr("attributes.POSITION element 1 is not finite"));
  json g = Triangle();
  g["nodes"][0]["scale"] = {1e308, 1e308, 1e308};
  g["nodes"][0]["translation"] = {1e308, 0, 0};
  EXPECT_THAT(ErrorOf(g), HasSubstr("not finite after the node transforms"));
}

// Each node lists the next one twice: 2^40 paths through 41 nodes.
TEST(GltfHostile, SharedNodesAreVisitedOnce) {
  json g = Triangle();
  g["nodes"] = json::array();
  for (int i = 0; i < 41; ++i) {
    json node = {{"mesh", 0}};
    if (i < 40) node["children"] = {i + 1, i + 1};
    g["nodes"].push_back(node);
  }
  const std::string e = ErrorOf(g);
  // Depth first: down children[0] to nodes[40], then nodes[39].children[1].
  EXPECT_THAT(e, HasSubstr("nodes[40] is reached a second time (from nodes[39].children[1])"));
  EXPECT_THAT(e, HasSubstr("at most one parent"));
}

TEST(GltfHostile, CyclesAndDeepHierarchies) {
  json g = Triangle();
  g["nodes"] = json::array({{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}});
  EXPECT_THAT(ErrorOf(g),
              HasSubstr("nodes[0] is reached a second time (from nodes[1].children[0])"));
  g["nodes"] = json::array();
  for (int i = 0; i < 100; ++i) g["nodes"].push_back({{"mesh", 0}, {"children", {i + 1}}});
  g["nodes"].push_back({{"mesh", 0}});
  EXPECT_THAT(ErrorOf(g), HasSubstr("nodes[64] is 64 levels deep, over the limit of 64 levels"));
  // Without scenes the roots are the nodes that are no node's child, so a
  // valid hierarchy is not taken for a shared node.
  g = Triangle();
  g.erase("scene");
  g.erase("scenes");
  g["nodes"] = json::array({{{"children", {1}}}, {{"mesh", 0}}});
  EXPECT_EQ(LoadGltf(Write("noscene.gltf", g)).primitives.size(), 1u);
}

TEST(GltfHostile, UnimplementedRequiredExtensions) {
  json g = Triangle();
  g["extensionsUsed"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
  g["extensionsRequired"] = {"KHR_texture_transform", "KHR_draco_mesh_compression"};
  const std::string e = ErrorOf(g);
  EXPECT_THAT(e, HasSubstr("extensionsRequired names KHR_texture_transform, "
                           "KHR_draco_mesh_compression"));
}

TEST(GltfHostile, TextureTransformIsRefusedWhereItIsUsed) {
  // KHR_texture_transform only in extensionsUsed (an exporter that wrote it
  // as optional): the texture would be placed wrongly without it.
  ImageU8 image;
  image.width = image.height = 2;
  image.channels = 1;
  image.pixels = {0, 255, 255, 0};
  json g = Textured(RealPng(TempDir(), image));
  g["extensionsUsed"] = {"KHR_texture_transform"};
  g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {
      {"KHR_texture_transform", {{"offset", {0.5, 0}}, {"scale", {2, 2}}}}};
  const std::string e = ErrorOf(g);
  EXPECT_THAT(e, HasSubstr("materials[0].pbrMetallicRoughness.baseColorTexture uses "
                           "KHR_texture_transform"));
  EXPECT_THAT(e, HasSubstr("bake the transform into TEXCOORD_0"));
  // The same texture without it loads.
  g["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"].erase("extensions");
  g.erase("extensionsUsed");
  EXPECT_NO_THROW(LoadGltf(Write("plain.gltf", g)));
}

TEST(GltfHostile, DevicesFifosDirectoriesAndHugeFilesAreNotRead) {
  const std::string dir = TempDir();
  EXPECT_THAT(ErrorOf(std::string("/dev/zero")), HasSubstr("character device"));
  const std::string glb = dir + "/zero.glb";
  std::filesystem::remove(glb);
  std::filesystem::create_symlink("/dev/zero", glb);
  EXPECT_THAT(ErrorOf(glb), HasSubstr("character device"));
  const std::string fifo = dir + "/fifo.gltf";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(ErrorOf(fifo), HasSubstr("FIFO"));
  const std::string sub = dir + "/dir.gltf";
  std::filesystem::create_directories(sub);
  EXPECT_THAT(ErrorOf(sub), HasSubstr("directory"));
  const std::string huge = dir + "/huge.gltf";  // sparse: no disk used
  { std::ofstream touch(huge); }
  std::filesystem::resize_file(huge, scenes::kMaxGltfBytes + 1);
  EXPECT_THAT(ErrorOf(huge), HasSubstr("over the limit of 512 MiB"));
  std::filesystem::remove(huge);
}

TEST(GltfHostile, ExternalBuffersAndImagesAreReadBounded) {
  const std::string dir = TempDir();
  const std::string fifo = dir + "/pipe.bin";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  json g = Triangle();
  g["buffers"][0]["uri"] = "pipe.bin";
  std::string e = ErrorOf(g);
  EXPECT_THAT(e, HasSubstr(fifo));
  EXPECT_THAT(e, HasSubstr("FIFO"));
  const std::string zero = dir + "/zero.png";
  std::filesystem::remove(zero);
  std::filesystem::create_symlink("/dev/zero", zero);
  g = Textured({});
  g["images"][0]["uri"] = "zero.png";
  e = ErrorOf(g);
  EXPECT_THAT(e, HasSubstr(zero));
  EXPECT_THAT(e, HasSubstr("character device"));
}

TEST(GltfHostile, ImageBombsAreRefusedOnTheirHeader) {
  const std::string dir = TempDir();
  std::string e = ErrorOf(Textured(PngClaiming(30000, 30000)));
  EXPECT_THAT(e, HasSubstr("images[0] 'bomb'"));
  EXPECT_THAT(e, HasSubstr("30000 x 30000 pixels, over the limit of 16384 pixels a side"));
  e = ErrorOf(Textured(PngClaiming(10000, 10000)));
  EXPECT_THAT(e, HasSubstr("over the limit of 67108864 (2^26) pixels"));
  e = ErrorOf(Textured(Bytes{'G', 'I', 'F', '8', '9', 'a', 0, 0}));
  EXPECT_THAT(e, HasSubstr("images[0] 'bomb': the image is neither PNG nor JPEG"));
  // An image in a buffer view that runs past its buffer.
  json g = Textured({});
  g["images"][0] = {{"bufferView", 0}, {"mimeType", "image/png"}};
  g["bufferViews"][0]["byteLength"] = 4096;
  EXPECT_THAT(ErrorOf(g),
              HasSubstr("images[0]: bufferViews[0] (byteOffset + byteLength) runs past"));
}

TEST(GltfHostile, AllImagesTogetherAreBounded) {
  const std::string dir = TempDir();
  const Bytes big = RealPng(dir, ImageU8{8192, 4096, 1, Bytes(std::size_t{8192} * 4096, 0)});
  json g = Textured(big);
  g["images"].push_back({{"uri", "data:image/png;base64," + Base64(PngClaiming(8192, 8192))}});
  EXPECT_THAT(ErrorOf(g), HasSubstr("images[1]: the file's images total more than 67108864"));
}

TEST(GltfHostile, TruncatedGlbBinChunk) {
  const std::string json_text = R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":8}]})";
  Bytes json_chunk(json_text.begin(), json_text.end());
  while (json_chunk.size() % 4) json_chunk.push_back(' ');
  Bytes glb = {'g', 'l', 'T', 'F', 2, 0, 0, 0, 0, 0, 0, 0};
  const auto le32 = [](Bytes& b, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  };
  le32(glb, static_cast<std::uint32_t>(json_chunk.size()));
  le32(glb, 0x4E4F534A);
  glb.insert(glb.end(), json_chunk.begin(), json_chunk.end());
  // The BIN chunk claims 8 bytes where the file holds its 8-byte header only.
  le32(glb, 8);
  le32(glb, 0x004E4942);
  const std::uint32_t length = static_cast<std::uint32_t>(glb.size());
  for (int i = 0; i < 4; ++i) glb[8 + i] = static_cast<std::uint8_t>(length >> (8 * i));
  const std::string path = TempDir() + "/truncated.glb";
  WriteFile(path, glb);
  EXPECT_THAT(ErrorOf(path), HasSubstr("BIN chunk"));
}

// Texels keep their stored values: not multiplied by alpha, as stb_image gave them.
TEST(GltfHostile, EmbeddedImagesDecodeAsStored) {
  const Bytes png = test::PngOf(2, 2, 4,
                                Bytes{200, 100, 50, 128, 200, 100, 50, 128,  //
                                      200, 100, 50, 128, 200, 100, 50, 128});
  const GltfModel m = LoadGltf(Write("rgba.gltf", Textured(png)));
  ASSERT_EQ(m.textures.size(), 1u);
  const Rgb t = m.textures[0]->Bilinear(0, 0.25f, 0.25f);
  EXPECT_FLOAT_EQ(t.r, SrgbToLinear(200 / 255.0f));
  EXPECT_FLOAT_EQ(t.g, SrgbToLinear(100 / 255.0f));
  EXPECT_FLOAT_EQ(t.b, SrgbToLinear(50 / 255.0f));
}

TEST(GltfHostile, EmbeddedJpegImagesDecode) {
  const std::string path = TempDir() + "/grey.jpg";
  const Bytes grey(8 * 4 * 3, 128);
  WriteImageAtomically(path, 8, 4, 3, "uint8", grey.data());
  json g = Textured(ReadFile(path));
  g["images"][0]["uri"] = "data:image/jpeg;base64," + Base64(ReadFile(path));
  const GltfModel m = LoadGltf(Write("jpeg.gltf", g));
  ASSERT_EQ(m.textures.size(), 1u);
  EXPECT_EQ(m.textures[0]->width(), 8);
  EXPECT_EQ(m.textures[0]->height(), 4);
  EXPECT_NEAR(m.textures[0]->Bilinear(0, 0.5f, 0.5f).g, SrgbToLinear(128 / 255.0f), 0.01f);
}

// FNV-1a over whole words, as the values were recorded.
template <typename T>
std::uint64_t Fnv(std::uint64_t h, T word) {
  std::uint64_t u = 0;
  std::memcpy(&u, &word, sizeof(T));
  return (h ^ u) * 1099511628211ull;
}

// The bundled crate decodes to the texels and geometry that tinygltf's
// stb_image path gave before the loader was replaced (hashes recorded then).
TEST(GltfHostile, BundledCrateIsUnchanged) {
  const GltfModel m = LoadGltf(std::string(GEOLOC_SOURCE_DIR) + "/assets/crate.gltf");
  ASSERT_EQ(m.textures.size(), 1u);
  ASSERT_EQ(m.primitives.size(), 1u);
  const MipTexture& t = *m.textures[0];
  ASSERT_EQ(t.width(), 64);
  ASSERT_EQ(t.height(), 64);
  std::uint64_t h = 1469598103934665603ull;
  for (int j = 0; j < t.height(); ++j) {
    for (int i = 0; i < t.width(); ++i) {
      const Rgb c = t.Bilinear(0, (i + 0.5f) / t.width(), (j + 0.5f) / t.height());
      for (float f : {c.r, c.g, c.b}) h = Fnv(h, f);
    }
  }
  EXPECT_EQ(h, 0x19505c84dd8cc8e3ull);
  const GltfPrimitive& p = m.primitives[0];
  std::uint64_t g = 1469598103934665603ull;
  for (const auto& v : p.positions) {
    for (int k = 0; k < 3; ++k) g = Fnv(g, v[k]);
  }
  for (const auto& v : p.uvs) {
    for (int k = 0; k < 2; ++k) g = Fnv(g, v[k]);
  }
  for (std::uint32_t i : p.indices) g = Fnv(g, i);
  EXPECT_EQ(g, 0xe4f4886933ddda13ull);
  EXPECT_EQ(p.texture, 0);
}

}  // namespace
}  // namespace geoloc::renderer
