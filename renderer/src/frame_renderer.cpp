#include "geoloc/renderer/frame_renderer.h"

#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/osmesa_frame_renderer.h"

namespace geoloc::renderer {

std::unique_ptr<FrameRenderer> MakeFrameRenderer(const scenes::Scenario& scenario, int threads) {
  if (scenario.renderer == scenes::RendererBackend::kOsmesa) {
    return std::make_unique<OsmesaFrameRenderer>(scenario, threads);
  }
  return std::make_unique<EmbreeFrameRenderer>(scenario, threads);
}

}  // namespace geoloc::renderer
