#include "geoloc/renderer/frame_renderer.h"

#include "geoloc/renderer/osmesa_renderer.h"
#include "geoloc/renderer/scenario_renderer.h"

namespace geoloc::renderer {

std::unique_ptr<FrameRenderer> MakeFrameRenderer(const scenes::Scenario& scenario, int threads) {
  if (scenario.renderer == scenes::RendererBackend::kOsmesa) {
    return std::make_unique<OsmesaScenarioRenderer>(scenario, threads);
  }
  return std::make_unique<ScenarioRenderer>(scenario, threads);
}

}  // namespace geoloc::renderer
