#include "geoloc/harness/imaging/linked_imaging.h"

#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/renderer/gltf_terrain.h"

namespace geoloc::harness {
namespace {

std::unique_ptr<ObservationSource> MakeRenderedSource(const scenes::Scenario& scenario,
                                                      std::uint64_t seed, std::uint64_t run_index,
                                                      int render_threads) {
  return std::make_unique<RenderedObservationSource>(
      scenario, seed, run_index, RenderedSourceOptionsFor(scenario, render_threads));
}

}  // namespace

const ImagingModule& LinkedImagingModule() {
  static const ImagingModule module = [] {
    ImagingModule m;
    m.make_rendered_source = MakeRenderedSource;
    m.load_terrain = renderer::LoadScenarioTerrain;  // heightmaps (GDAL) and glTF grounds
    return m;
  }();
  return module;
}

}  // namespace geoloc::harness
