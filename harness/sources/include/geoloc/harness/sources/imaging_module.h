#pragma once
// The image pipeline as a separately loaded module. Image formation
// (Embree, OSMesa), image I/O (OpenImageIO) and AprilTag detection pull
// in some 260 shared libraries, whose loading and relocation would cost
// every start (docs/performance.md, "Start-up, the loiter altitude stage and the sweep"). They are
// linked into one module, geoloc_imaging.so (app/CMakeLists.txt), which the
// command line loads only when a command forms or reads images: `geoloc
// --help` and a synthetic montecarlo, sweep or budget never load it.
//
// This header is all the synthetic core (geoloc_harness) knows of it: a
// table of entry points, filled in by the module (or by a program that
// links geoloc_harness_imaging directly: linked_imaging.h). The module is
// built in the same build as the program that loads it (same compiler,
// same headers), so C++ types cross the boundary; kImagingModuleAbi guards
// against a stale module all the same.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "geoloc/harness/sources/observation.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/terrain.h"

namespace geoloc::harness {

inline constexpr int kImagingModuleAbi = 2;
inline constexpr const char* kImagingModuleFile = "geoloc_imaging.so";
// extern "C" const ImagingModule* geoloc_imaging_module_v1(): the one
// symbol the module exports.
inline constexpr const char* kImagingModuleEntry = "geoloc_imaging_module_v1";

struct ImagingModule {
  int abi = kImagingModuleAbi;
  // The rendered observation source of one Monte Carlo run (montecarlo,
  // sweep and budget in rendered mode): the scenario's detector block,
  // `render_threads` renderer threads (0 = all cores). Throws as the
  // RenderedObservationSource constructor does.
  std::unique_ptr<ObservationSource> (*make_rendered_source)(const scenes::Scenario& scenario,
                                                             std::uint64_t seed,
                                                             std::uint64_t run_index,
                                                             int render_threads) = nullptr;
  // The scenario's terrain, a heightmap read with GDAL (scenes/heightmap_reader.h:
  // LoadTerrain), tag pads pressed, or a glTF ground's mesh
  // (renderer/gltf_terrain.h). Throws scenes::InputError.
  scenes::Terrain (*load_terrain)(const scenes::Scenario& scenario) = nullptr;
  // The command line's image commands (app/imaging_commands.h); opaque to
  // the harness. Null in a module linked into a program other than geoloc.
  const void* app_commands = nullptr;
};

// The module cannot be found or loaded, or is not this build's: a broken
// installation. The message names every path tried and the loader's error.
class ImagingModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The module: the one handed to ProvideImagingModule, else
// geoloc_imaging.so loaded on first use (thread-safe; never unloaded) from
// the first of ImagingModuleSearchPaths() that exists. Throws
// ImagingModuleError.
const ImagingModule& Imaging();

// For programs that link geoloc_harness_imaging directly (tests,
// benchmarks): use `module` (LinkedImagingModule()) instead of loading one.
// Call before the first Imaging().
void ProvideImagingModule(const ImagingModule* module);

// Where the module is looked for, in order: beside the executable (the
// build tree, and an install that keeps them together), then the installed
// place, GEOLOC_MODULE_FROM_BIN from the executable's directory
// (cmake/Install.cmake: <prefix>/bin -> <prefix>/lib/geoloc).
std::vector<std::string> ImagingModuleSearchPaths();

}  // namespace geoloc::harness
