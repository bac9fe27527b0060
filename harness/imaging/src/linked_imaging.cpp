#include "geoloc/harness/imaging/linked_imaging.h"

#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/renderer/gltf_terrain.h"

namespace geoloc::harness {
namespace {

std::unique_ptr<ObservationSource> MakeAnyRenderedSource(const scenes::Scenario& scenario,
                                                         std::uint64_t seed,
                                                         std::uint64_t run_index,
                                                         int render_threads) {
  return MakeRenderedSource(scenario, seed, run_index, render_threads);
}

}  // namespace

const ImagingModule& LinkedImagingModule() {
  static const ImagingModule module = [] {
    ImagingModule m;
    m.make_rendered_source = MakeAnyRenderedSource;
    m.load_terrain = renderer::LoadScenarioTerrain;  // heightmaps (GDAL) and glTF grounds
    return m;
  }();
  return module;
}

}  // namespace geoloc::harness
