#include "geoloc/renderer/embree_frame_renderer.h"

#include <chrono>

namespace geoloc::renderer {

EmbreeFrameRenderer::EmbreeFrameRenderer(const scenes::Scenario& scenario, int threads,
                                         PixelWindow window)
    : setup_(scenario, window), threads_(threads) {
  scene_ = std::make_unique<EmbreeScene>(device_, setup_.shared_mesh());
  integrator_ = std::make_unique<SunSkyIntegrator>(setup_.sun_sky());
  EmbreeTracerOptions options;
  options.threads = threads;
  tracer_ = std::make_unique<EmbreeTracer>(*scene_, setup_.camera(), *integrator_, options);
}

RenderedFrame EmbreeFrameRenderer::Render(int frame) const {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<geometry::Rigid3d> poses = setup_.SamplePoses(frame);
  std::vector<PixelWindow> windows = setup_.Windows(poses);
  std::vector<Film> films = tracer_->Render(poses, windows);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return setup_.Finish(frame, setup_.FramePose(frame), std::move(windows), std::move(films), ms,
                       threads_);
}

RenderedFrame EmbreeFrameRenderer::RenderAt(const geometry::Rigid3d& nav_from_camera,
                                            int frame) const {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PixelWindow> windows = setup_.Windows({nav_from_camera});
  std::vector<Film> films = tracer_->Render({nav_from_camera}, windows);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return setup_.Finish(frame, nav_from_camera, std::move(windows), std::move(films), ms, threads_);
}

nlohmann::json EmbreeFrameRenderer::Sidecar(
    const RenderedFrame& frame,
    const std::vector<std::pair<std::string, std::string>>& files) const {
  return setup_.Sidecar(frame, files);
}

}  // namespace geoloc::renderer
