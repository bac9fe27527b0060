// libFuzzer target: geoloc::renderer::LoadGltf on the input written to a
// private temporary file: <tmp>/input.glb when the input starts with the GLB
// magic "glTF", else <tmp>/input.gltf (JSON). Seeds are plain .gltf/.glb
// files; a crash artifact is one too (rename it to .gltf or .glb).
//
// Expected: a model, or geoloc::scenes::InputError. Anything else (another
// exception, a crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fuzz_util.h"
#include "geoloc/renderer/gltf_model.h"
#include "geoloc/scenes/input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = geoloc::fuzz::WriteTempFile(data, size, glb ? ".glb" : ".gltf");
  try {
    const geoloc::renderer::GltfModel model = geoloc::renderer::LoadGltf(path);
    (void)model;
    geoloc::fuzz::Accepted();
  } catch (const geoloc::scenes::InputError& e) {
    geoloc::fuzz::Rejected(e);
    // A clear rejection of bad input.
  }
  return 0;
}
