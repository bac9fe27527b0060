#pragma once
// Image files through OpenImageIO, written atomically: to a temporary name
// in the same directory, then renamed over the target (as
// harness/atomic_file.h does for text).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "geoloc/scenes/camera_model.h"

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

// The image as PNG bytes in memory (default compression), and as a data:
// URI (RFC 2397, base64) that an HTML page shows without a file (the
// reports' frames). Throws std::runtime_error when encoding fails or the
// image is empty or its pixel count does not match its size.
std::string EncodePng(const ImageU8& image);
std::string PngDataUri(const ImageU8& image);

// Caps on an image read from the user's files (textures, glTF images),
// checked on the header before a pixel is allocated or decoded: a small
// compressed file can claim a size that would take gigabytes to decode.
// The same bounds as a camera's image (scenes/camera_model.h): one source.
inline constexpr int kMaxImageSide = scenes::kMaxImageSidePx;              // pixels a side
inline constexpr std::uint64_t kMaxImagePixels = scenes::kMaxImagePixels;  // pixels in all

// Throws geoloc::scenes::InputError, the message starting with `where` (the
// file, and the image in it), unless width and height are in
// [1, kMaxImageSide] with at most kMaxImagePixels pixels, depth is 1 and
// channels is in [1, 4]. Returns width * height * channels (values, computed
// with checked arithmetic).
std::size_t CheckImageHeader(const std::string& where, int width, int height, int depth,
                             int channels);

// Throws geoloc::scenes::InputError unless the file at `path` starts with the
// signature of a PNG or a JPEG, the formats read from user files. Others
// (EXR, TIFF, ...) go to decoders whose headers can claim gigabytes before
// any size is known (an EXR string attribute of 2 GB, found by fuzzing).
void CheckImageFormat(const std::string& path, const std::string& what);
// The same test on bytes in memory: "png", "jpeg", or "" for anything else.
std::string ImageFormatOf(const unsigned char* bytes, std::size_t size);

// What an image file's header says, read without decoding a pixel.
struct ImageFileInfo {
  int width = 0;     // pixels
  int height = 0;    // pixels
  int channels = 0;  // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int bits = 0;      // bits per channel value (8, 16, ...)
};

// The header of `path`, with the checks of ReadImageU8 (a regular file
// under the cap, PNG or JPEG, a size within the caps), before any decoding.
// Throws geoloc::scenes::InputError naming the path.
ImageFileInfo ReadImageInfo(const std::string& path);

// Reads an 8-bit image (tests, tools). Throws geoloc::scenes::InputError
// naming the path when the file is not a regular file, is too large, claims
// a size over the caps above or cannot be decoded. A 16-bit file is scaled
// to 8 bits by OpenImageIO (v * 255 / 65535, rounded).
ImageU8 ReadImageU8(const std::string& path);

}  // namespace geoloc::renderer
