#include "geoloc/renderer/osmesa_frame_renderer.h"

#include <GL/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "geoloc/scenes/camera_pose.h"
#include "osmesa_scene.h"

namespace geoloc::renderer {

std::string OsmesaOptions::Check() const {
  if (llvmpipe_threads < 0) return "llvmpipe_threads must be >= 0 (0 = the renderer's threads)";
  if (!(distortion_oversample >= 0.5 && distortion_oversample <= 4.0)) {
    return "distortion_oversample must be in [0.5, 4]";
  }
  if (max_tile_px < 64) return "max_tile_px must be >= 64";
  if (!(max_anisotropy >= 1.0f)) return "max_anisotropy must be >= 1";
  return "";
}

OsmesaFrameRenderer::OsmesaFrameRenderer(const scenes::Scenario& scenario, int threads,
                                         PixelWindow window, OsmesaOptions options)
    : setup_(scenario, window), threads_(threads), options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("OsmesaOptions: " + bad);
  }
  if (setup_.region() == scenes::RenderRegion::kTags) {
    // docs/renderer.md, "Tag windows": the rasteriser draws whole frames.
    throw WorldError(
        (scenario.source_path.empty() ? std::string("<scenario>") : scenario.source_path) +
        ": render.region: tags is not supported by renderer: osmesa, which rasterises whole "
        "frames; use render.region: full (--set render.region=full) or renderer: embree "
        "(--renderer embree)");
  }
  const int lp_threads = options_.llvmpipe_threads > 0 ? options_.llvmpipe_threads : threads;
  context_ = std::make_unique<OsmesaContext>(lp_threads);
  scene_ = std::make_unique<OsmesaScene>();
  OsmesaScene& sc = *scene_;
  UploadScene(setup_.mesh(), setup_.sun_sky(), options_.max_anisotropy, *context_, sc);
  const size_t tris = sc.normal.size() / 3;
  if (setup_.sun_sky().shadows &&
      std::find(sc.caster.begin(), sc.caster.end(), 1) != sc.caster.end()) {
    BuildShadowMap(sc, *context_, options_.shadow_map_px, setup_.sun_sky().shadow_offset_m);
    sc.rgba_sky.resize(12 * tris);
  }

  // Views.
  const TabulatedCamera& cam = setup_.camera();
  const scenes::CameraIntrinsics& k = setup_.camera_model().intrinsics();
  const int spp = cam.samples_per_pixel();
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
  std::vector<int> every(spp);
  for (int s = 0; s < spp; ++s) every[s] = s;
  sc.all = MakeView(cam, k, options_.distortion_oversample, every, n);
  if (spp > 1 && setup_.scenario().render.motion_blur) {
    for (int s = 0; s < spp; ++s) {
      sc.single.push_back(MakeView(cam, k, options_.distortion_oversample, {s}, 1));
    }
  }
}

bool OsmesaFrameRenderer::draws_shadows() const { return scene_->shadow.enabled; }

OsmesaFrameRenderer::~OsmesaFrameRenderer() {
  try {
    // Off the scene's colour buffer (RenderFilm leaves it current) before
    // the scene frees it: OSMesa flushes into the current buffer when
    // another context is made current.
    if (context_) context_->Park();
    if (scene_ && !scene_->textures.empty()) {
      glDeleteTextures(static_cast<GLsizei>(scene_->textures.size()), scene_->textures.data());
    }
  } catch (const std::exception&) {
    // The context goes with its textures anyway.
  }
}

Film OsmesaFrameRenderer::RenderFilm(const std::vector<geometry::Rigid3d>& sample_poses,
                                     const std::vector<double>& sample_times) const {
  OsmesaScene& sc = *scene_;
  const TabulatedCamera& cam = setup_.camera();
  const int spp = cam.samples_per_pixel();
  if (sample_poses.size() != 1 && static_cast<int>(sample_poses.size()) != spp) {
    throw std::invalid_argument("OsmesaFrameRenderer: give one pose, or one per sample (" +
                                std::to_string(spp) + ")");
  }
  if (sample_times.size() != 1 && sample_times.size() != sample_poses.size()) {
    throw std::invalid_argument("OsmesaFrameRenderer: give one time, or one per pose");
  }
  const bool moving = setup_.mesh().any_moving_tag();
  const auto time_of = [&](size_t s) { return sample_times[sample_times.size() == 1 ? 0 : s]; };
  // One view for all samples where every sample sees the same scene: the
  // same pose and, when tags move, the same time.
  bool one_pose = true;
  for (size_t s = 0; s < sample_poses.size(); ++s) {
    const geometry::Rigid3d& p = sample_poses[s];
    one_pose = one_pose && p.translation == sample_poses[0].translation &&
               p.rotation == sample_poses[0].rotation && (!moving || time_of(s) == time_of(0));
  }
  if (!one_pose && sc.single.empty()) {
    throw std::invalid_argument(
        "OsmesaFrameRenderer: one pose per sample needs render.motion_blur");
  }
  Film film(cam.window().width, cam.window().height, spp);
  const auto draw_view = [&](const OsmesaView& view, const geometry::Rigid3d& nav_from_camera) {
    DrawView(sc, *context_, view, nav_from_camera, options_.max_tile_px, threads_);
  };
  const auto resolve = [&](const OsmesaView& view) { ResolveView(sc, view, cam, film, threads_); };

  if (one_pose) {
    if (moving) PlaceMovingTags(setup_.mesh(), time_of(0), sc);
    draw_view(sc.all, sample_poses[0]);
    resolve(sc.all);
  } else {
    for (int s = 0; s < spp; ++s) {
      if (moving) PlaceMovingTags(setup_.mesh(), time_of(static_cast<size_t>(s)), sc);
      draw_view(sc.single[s], sample_poses[sample_poses.size() == 1 ? 0 : s]);
      resolve(sc.single[s]);
    }
  }
  return film;
}

RenderedFrame OsmesaFrameRenderer::Finish(const std::vector<geometry::Rigid3d>& sample_poses,
                                          const std::vector<double>& sample_times,
                                          const geometry::Rigid3d& nav_from_camera,
                                          int frame) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Film> films;
  films.push_back(RenderFilm(sample_poses, sample_times));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return setup_.Finish(frame, nav_from_camera, {setup_.camera().window()}, std::move(films), ms,
                       threads_);
}

RenderedFrame OsmesaFrameRenderer::Render(int frame) const {
  return Finish(setup_.SamplePoses(frame), setup_.SampleTimes(frame), setup_.FramePose(frame),
                frame);
}

RenderedFrame OsmesaFrameRenderer::RenderAt(const geometry::Rigid3d& nav_from_camera,
                                            int frame) const {
  return Finish({nav_from_camera}, {scenes::FrameTime(setup_.scenario(), frame)}, nav_from_camera,
                frame);
}

nlohmann::json OsmesaFrameRenderer::Sidecar(
    const RenderedFrame& frame,
    const std::vector<std::pair<std::string, std::string>>& files) const {
  nlohmann::json j = setup_.Sidecar(frame, files);
  j["renderer"] = "osmesa";
  return j;
}

}  // namespace geoloc::renderer
