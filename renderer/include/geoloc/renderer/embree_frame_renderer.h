#pragma once
// The Embree backend: the scene mesh as an Embree BVH (embree_scene.h),
// traced by the render loop (embree_tracer.h) and shaded by the SunSky
// integrator with shadow rays (integrator.h). docs/renderer.md, "Ray tracer".
#include <memory>

#include "geoloc/renderer/embree_device.h"
#include "geoloc/renderer/embree_scene.h"
#include "geoloc/renderer/embree_tracer.h"
#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/renderer/integrator.h"

namespace geoloc::renderer {

class EmbreeFrameRenderer final : public FrameRenderer {
 public:
  // `threads` 0 = all cores. `window` renders part of the image. Throws
  // WorldError naming the file and field for a bad scenario or world.
  explicit EmbreeFrameRenderer(const scenes::Scenario& scenario, int threads = 0,
                               PixelWindow window = {});

  const FrameSetup& setup() const override { return setup_; }
  const EmbreeScene& scene() const { return *scene_; }
  const EmbreeTracer& tracer() const { return *tracer_; }
  const SunSkyIntegrator& integrator() const { return *integrator_; }

  RenderedFrame Render(int frame) const override;
  RenderedFrame RenderAt(const geometry::Rigid3d& nav_from_camera, int frame) const override;
  nlohmann::json Sidecar(
      const RenderedFrame& frame,
      const std::vector<std::pair<std::string, std::string>>& files) const override;

 private:
  FrameSetup setup_;
  int threads_;
  EmbreeDevice device_;
  std::unique_ptr<EmbreeScene> scene_;
  std::unique_ptr<SunSkyIntegrator> integrator_;
  std::unique_ptr<EmbreeTracer> tracer_;
};

}  // namespace geoloc::renderer
