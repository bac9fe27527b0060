// libFuzzer target: geoloc::renderer::LoadTexture (OpenImageIO) on the input
// written to a private temporary file whose extension follows the input's
// magic bytes: .jpg for FF D8 FF, .exr for 76 2F 31 01, else .png. Seeds are
// plain image files; so is a crash artifact (give it the same extension).
//
// Expected: a texture, or geoloc::scenes::InputError (LoadTexture reads only
// PNG and JPEG; the .exr path checks that others are refused by their first
// bytes). Anything else (another exception, a crash, a sanitizer report, a
// hang, an allocation over libFuzzer's -malloc_limit_mb) is a finding.
//
// PNG chunks carry a CRC that libpng checks, so nearly every mutation of a
// PNG would die at the first chunk; the custom mutator below recomputes the
// CRC of every whole chunk after libFuzzer's own mutation, so that mutated
// headers (sizes, bit depths, colour types) reach the decoder and our checks.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fuzz_util.h"
#include "geoloc/renderer/texture.h"
#include "geoloc/scenes/input_file.h"

namespace {

std::uint32_t Crc32(const std::uint8_t* p, std::size_t n) {  // PNG's (ISO 3309) CRC
  static const auto table = [] {
    struct Table {
      std::uint32_t v[256];
    } t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t.v[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table.v[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Rewrites the CRC of each complete chunk of a PNG in place.
void FixPngCrcs(std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) return;
  std::size_t at = 8;
  while (at + 12 <= size) {
    const std::uint64_t length =
        (std::uint64_t{data[at]} << 24) | (data[at + 1] << 16) | (data[at + 2] << 8) | data[at + 3];
    if (length > size - at - 12) return;  // a truncated chunk: left as it is
    const std::uint32_t crc = Crc32(data + at + 4, 4 + length);
    std::uint8_t* out = data + at + 8 + length;
    out[0] = static_cast<std::uint8_t>(crc >> 24);
    out[1] = static_cast<std::uint8_t>(crc >> 16);
    out[2] = static_cast<std::uint8_t>(crc >> 8);
    out[3] = static_cast<std::uint8_t>(crc);
    at += 12 + length;
  }
}

const char* ExtensionFor(const std::uint8_t* data, std::size_t size) {
  const auto starts = [&](const char* magic, std::size_t n) {
    return size >= n && std::memcmp(data, magic, n) == 0;
  };
  if (starts("\xFF\xD8\xFF", 3)) return ".jpg";
  if (starts("\x76\x2F\x31\x01", 4)) return ".exr";
  return ".png";
}

}  // namespace

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int /*seed*/) {
  size = LLVMFuzzerMutate(data, size, max_size);
  FixPngCrcs(data, size);
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = geoloc::fuzz::WriteTempFile(data, size, ExtensionFor(data, size));
  try {
    const geoloc::renderer::MipTexture texture =
        geoloc::renderer::LoadTexture(path, geoloc::renderer::TextureWrap::kRepeat);
    (void)texture;
    geoloc::fuzz::Accepted();
  } catch (const geoloc::scenes::InputError& e) {
    geoloc::fuzz::Rejected(e);
    // A clear rejection of bad input.
  }
  return 0;
}
