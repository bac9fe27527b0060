#pragma once
// PNG files made byte by byte for the hostile-input tests: exact pixels no
// writer has converted (e.g. un-multiplied by alpha), and headers that claim
// sizes the pixels do not have. zlib does the deflate and the CRCs, and
// tinygltf's own base64 the data: URIs, so nothing here re-implements them.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace tinygltf {
// Exported by Debian's libtinygltf; declared in tiny_gltf.h only under
// TINYGLTF_IMPLEMENTATION, which must not be defined here.
std::string base64_encode(unsigned char const* bytes, unsigned int len);
}  // namespace tinygltf

namespace geoloc::test {

using Bytes = std::vector<std::uint8_t>;

inline std::string Base64(const Bytes& bytes) {
  return tinygltf::base64_encode(bytes.data(), static_cast<unsigned int>(bytes.size()));
}

inline void PutBe32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

// Appends one chunk (length, type, data, CRC over type and data).
inline void PutChunk(Bytes& png, const char* type, const Bytes& data) {
  const std::size_t at = png.size();
  png.resize(at + 8);
  PutBe32(png, at, static_cast<std::uint32_t>(data.size()));
  std::memcpy(&png[at + 4], type, 4);
  png.insert(png.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, &png[at + 4], static_cast<uInt>(data.size() + 4));
  png.resize(png.size() + 4);
  PutBe32(png, png.size() - 4, static_cast<std::uint32_t>(crc));
}

// An 8-bit PNG of exactly these pixels, row-major, `channels` per pixel
// (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA), rows unfiltered.
inline Bytes PngOf(std::uint32_t width, std::uint32_t height, int channels, const Bytes& pixels) {
  static const std::uint8_t kColourType[] = {0, 0, 4, 2, 6};
  const std::size_t row = std::size_t{width} * channels;
  if (channels < 1 || channels > 4 || pixels.size() != row * height) {
    throw std::invalid_argument("PngOf: pixels do not match the size");
  }
  Bytes raw;
  for (std::uint32_t y = 0; y < height; ++y) {
    raw.push_back(0);  // filter type None
    raw.insert(raw.end(), pixels.begin() + row * y, pixels.begin() + row * (y + 1));
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  Bytes packed(packed_size);
  if (compress(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size())) != Z_OK) {
    throw std::runtime_error("PngOf: zlib compress failed");
  }
  packed.resize(packed_size);
  Bytes png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Bytes ihdr(13, 0);
  PutBe32(ihdr, 0, width);
  PutBe32(ihdr, 4, height);
  ihdr[8] = 8;  // bit depth
  ihdr[9] = kColourType[channels];
  PutChunk(png, "IHDR", ihdr);
  PutChunk(png, "IDAT", packed);
  PutChunk(png, "IEND", {});
  return png;
}

// A valid 2 x 2 RGB PNG whose header then claims width x height (its CRC
// fixed): the header of a decompression bomb, a few dozen bytes long.
inline Bytes PngClaiming(std::uint32_t width, std::uint32_t height) {
  Bytes png = PngOf(2, 2, 3, Bytes(12, 7));
  PutBe32(png, 16, width);  // IHDR: length 8..11, "IHDR" 12..15, data 16..28, CRC 29..32
  PutBe32(png, 20, height);
  PutBe32(png, 29, static_cast<std::uint32_t>(crc32(0L, &png[12], 17)));
  return png;
}

}  // namespace geoloc::test
