#include "geoloc/renderer/embree_frame_renderer.h"

#include <chrono>
#include <memory>

#include "geoloc/scenes/camera_pose.h"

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

std::vector<Film> EmbreeFrameRenderer::Trace(const std::vector<geometry::Rigid3d>& poses,
                                             const std::vector<double>& times,
                                             const std::vector<PixelWindow>& windows) const {
  // The moving tags at each sample time, in scenes of this call's own: the
  // static scene is shared by concurrent frames and never changes.
  std::vector<std::unique_ptr<EmbreeMovingTags>> moving;
  std::vector<RTCSceneTy*> moving_scenes;
  if (setup_.mesh().any_moving_tag() && !windows.empty()) {
    for (const double t : times) {
      moving.push_back(std::make_unique<EmbreeMovingTags>(*scene_, t));
      moving_scenes.push_back(moving.back()->scene());
    }
  }
  return tracer_->Render(poses, windows, moving_scenes);
}

RenderedFrame EmbreeFrameRenderer::Render(int frame) const {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> times = setup_.SampleTimes(frame);
  const std::vector<geometry::Rigid3d> poses = setup_.SamplePoses(frame);
  std::vector<PixelWindow> windows = setup_.Windows(poses, times);
  std::vector<Film> films = Trace(poses, times, windows);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return setup_.Finish(frame, setup_.FramePose(frame), std::move(windows), std::move(films), ms,
                       threads_);
}

RenderedFrame EmbreeFrameRenderer::RenderAt(const geometry::Rigid3d& nav_from_camera,
                                            int frame) const {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> times = {scenes::FrameTime(setup_.scenario(), frame)};
  std::vector<PixelWindow> windows = setup_.Windows({nav_from_camera}, times);
  std::vector<Film> films = Trace({nav_from_camera}, times, windows);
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
