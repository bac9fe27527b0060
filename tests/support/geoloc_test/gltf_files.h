#pragma once
// glTF files of known analytic shape for the terrain tests: triangles given
// in NED, written as glTF 2.0 (+Y up: glTF (x, y, z) = (east, -down,
// -north), the inverse of the loader's (north, east, down) = (-z, x, -y)),
// one float VEC3 position accessor and uint32 indices in a data: buffer.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace geoloc::test {

inline std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static const char* kChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t b = (std::uint32_t{bytes[i]} << 16) |
                            (i + 1 < bytes.size() ? std::uint32_t{bytes[i + 1]} << 8 : 0u) |
                            (i + 2 < bytes.size() ? std::uint32_t{bytes[i + 2]} : 0u);
    out += kChars[(b >> 18) & 63];
    out += kChars[(b >> 12) & 63];
    out += i + 1 < bytes.size() ? kChars[(b >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kChars[b & 63] : '=';
  }
  return out;
}

// Writes the triangles (three `indices` each into `ned`) to `path`.
inline void WriteNedGltf(const std::string& path, const std::vector<Eigen::Vector3d>& ned,
                         const std::vector<std::uint32_t>& indices) {
  std::vector<std::uint8_t> buffer;
  const auto put = [&buffer](const void* p, size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    buffer.insert(buffer.end(), b, b + n);
  };
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (const Eigen::Vector3d& v : ned) {
    const float g[3] = {static_cast<float>(v.y()), static_cast<float>(-v.z()),
                        static_cast<float>(-v.x())};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], g[a]);
      hi[a] = std::max(hi[a], g[a]);
    }
    put(g, sizeof g);
  }
  const size_t index_offset = buffer.size();
  put(indices.data(), indices.size() * sizeof(std::uint32_t));
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out.precision(9);
  out << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"mesh": 0}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": )"
      << buffer.size() << R"(, "uri": "data:application/octet-stream;base64,)" << Base64(buffer)
      << R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": )"
      << index_offset << R"(},
                  {"buffer": 0, "byteOffset": )"
      << index_offset << R"(, "byteLength": )" << buffer.size() - index_offset << R"(}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": )"
      << ned.size() << R"(, "type": "VEC3", "min": [)" << lo[0] << ", " << lo[1] << ", " << lo[2]
      << "], \"max\": [" << hi[0] << ", " << hi[1] << ", " << hi[2] << R"(]},
                {"bufferView": 1, "componentType": 5125, "count": )"
      << indices.size() << R"(, "type": "SCALAR"}]})";
}

// A square pyramid of height `height_m` over the base |north|, |east| <=
// `half_m` (apex at north 0, east 0, down -height_m; base at down 0), on a
// level floor at down 0 over |north|, |east| <= `floor_half_m` (two
// triangles under the pyramid as well): the highest surface is
//   down = -height_m (1 - max(|north|, |east|) / half_m) inside the base, 0 on the floor.
inline void WritePyramidGltf(const std::string& path, double height_m, double half_m,
                             double floor_half_m) {
  const double b = half_m, f = floor_half_m;
  const std::vector<Eigen::Vector3d> v = {{0, 0, -height_m}, {b, b, 0},  {b, -b, 0},  {-b, -b, 0},
                                          {-b, b, 0},  // apex, base corners
                                          {f, f, 0},         {f, -f, 0}, {-f, -f, 0}, {-f, f, 0}};
  const std::vector<std::uint32_t> i = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 5, 6, 7, 5, 7, 8};
  WriteNedGltf(path, v, i);
}

}  // namespace geoloc::test
