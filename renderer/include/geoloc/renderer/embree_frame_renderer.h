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

  // Frame k: the moving tags where they are at each sample's time (with
  // motion blur, so their own motion blurs too).
  RenderedFrame Render(int frame) const override;
  // At a given pose, the moving tags where they are at frame k's time.
  RenderedFrame RenderAt(const geometry::Rigid3d& nav_from_camera, int frame) const override;
  nlohmann::json Sidecar(
      const RenderedFrame& frame,
      const std::vector<std::pair<std::string, std::string>>& files) const override;

 private:
  // The films of `windows` at the sample poses, the moving tags where they
  // are at the sample times (one per pose).
  std::vector<Film> Trace(const std::vector<geometry::Rigid3d>& poses,
                          const std::vector<double>& times,
                          const std::vector<PixelWindow>& windows) const;

  FrameSetup setup_;
  int threads_;
  EmbreeDevice device_;
  std::unique_ptr<EmbreeScene> scene_;
  std::unique_ptr<SunSkyIntegrator> integrator_;
  std::unique_ptr<EmbreeTracer> tracer_;
};

}  // namespace geoloc::renderer
