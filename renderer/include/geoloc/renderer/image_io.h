#pragma once
// Image files through OpenImageIO, written atomically: to a temporary name
// in the same directory, then renamed over the target (as
// harness/atomic_file.h does for text).
#include <cstdint>
#include <string>
#include <vector>

namespace geoloc::renderer {

struct ImageU8 {
  int width = 0;                     // pixels
  int height = 0;                    // pixels
  int channels = 1;                  // 1 grey, 3 RGB
  std::vector<std::uint8_t> pixels;  // row-major, channels interleaved, row 0 at the top
};

// `type`: "uint8", "uint16" or "float"; `data` holds width * height * channels
// values of that type. PNGs use fast compression (level 1, "up" filter).
// Throws std::runtime_error naming the path on failure.
void WriteImageAtomically(const std::string& path, int width, int height, int channels,
                          const std::string& type, const void* data);
void WritePng(const std::string& path, const ImageU8& image);

// Reads an 8-bit image (tests, tools). Throws std::runtime_error naming the path.
ImageU8 ReadImageU8(const std::string& path);

}  // namespace geoloc::renderer
