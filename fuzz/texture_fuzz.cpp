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
// CRC of every whole chunk after libFuzzer's own mutation (fuzz::FixPngCrcs), so that mutated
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
  geoloc::fuzz::FixPngCrcs(data, size);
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
