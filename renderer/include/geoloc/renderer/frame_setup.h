#pragma once
// What every image backend needs to render a scenario's frames, built once
// and shared (docs/renderer.md, "Frames"): the checked scenario, the one
// camera model and its tabulated rays, the scene mesh, the light and the
// development settings; the truth camera pose of each frame and of each
// motion-blur sample; a tag's analytic image position; and the frame's
// sidecar. A backend only turns the mesh into pixels for given poses.
//
// Frame k is at t = scenes::FrameTime(k) with nav_from_camera =
// scenes::TruthNavFromCamera(t) (scenes/camera_pose.h, the pose the
// synthetic mode projects through).
#include <Eigen/Core>
#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/develop.h"
#include "geoloc/renderer/film.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/renderer/sun_sky.h"
#include "geoloc/renderer/tag_windows.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::renderer {

// A tag's analytic image position: its centre and corners (AprilTag's
// detection order) through the camera model, distortion included.
struct ProjectedPoint {
  bool in_front = false;                         // z > 0 in the camera frame
  bool in_image = false;                         // in front and inside the image
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // OpenCV pixel convention (valid if in_front)
};
struct TagProjection {
  ProjectedPoint centre;
  std::array<ProjectedPoint, 4> corners;
  bool in_view = false;  // the centre and all four corners in the image
};
TagProjection ProjectTag(const scenes::CameraModel& camera,
                         const geometry::Rigid3d& nav_from_camera, const TagInstance& tag);

// One rendered frame.
struct RenderedFrame {
  int frame = 0;
  double time_s = 0.0;
  geometry::Rigid3d nav_from_camera;                          // at the frame time (mid-exposure)
  scenes::RenderRegion region = scenes::RenderRegion::kFull;  // kFull or kTags
  PixelWindow area;  // the rendered part of the image (the camera's window), full-image pixels
  // What was traced, full-image pixels: `area` for region full; the tag
  // windows (tag_windows.h) for tags, none when no tag's print reaches the
  // image (a frame that costs nothing).
  std::vector<PixelWindow> windows;
  std::vector<Film> films;  // one per window, its size
  // The area's 8-bit image. For tags: the windows' pixels (the same bytes as
  // the whole frame's), elsewhere kTagWindowBackground, with a one-pixel
  // kTagWindowBorder frame just outside each window.
  ImageU8 image;
  double render_ms = 0.0;   // tracing or rasterising, and shading
  double develop_ms = 0.0;  // image development (develop.h)
};

// The area's film: the film for region full; for tags the windows' films on
// a film that saw nothing elsewhere (zero radiance, +inf depth, no tag).
Film WholeFilm(const RenderedFrame& frame);

DevelopOptions DevelopOptionsFor(const scenes::RenderSpec& render);

class FrameSetup {
 public:
  // Runs Scenario::Check() (WorldError naming the file otherwise), loads the
  // world (WorldError naming the file and field) and tabulates the camera's
  // rays for `window` (the whole image by default); tag windows lie in it.
  explicit FrameSetup(const scenes::Scenario& scenario, PixelWindow window = {});

  const scenes::Scenario& scenario() const { return scenario_; }
  const scenes::CameraModel& camera_model() const { return model_; }
  const TabulatedCamera& camera() const { return *camera_; }
  const SceneMesh& mesh() const { return *mesh_; }
  const std::shared_ptr<const SceneMesh>& shared_mesh() const { return mesh_; }
  const SunSkyOptions& sun_sky() const { return sun_sky_; }

  // The truth camera at frame k's time.
  geometry::Rigid3d FramePose(int frame) const;
  // The time of each sample: the frame's time (one entry), or with motion
  // blur spread over [t - T/2, t + T/2] (T = exposure_time_s), sample s at
  // time slot (s * m) mod spp (m coprime to spp, so time and stratum
  // decorrelate).
  std::vector<double> SampleTimes(int frame) const;
  // One pose per sample time: the truth camera then.
  std::vector<geometry::Rigid3d> SamplePoses(int frame) const;
  // The tags where they are at each time (SceneMesh::TagsAt): what the
  // analytic truth and both backends draw for a frame whose samples are at
  // `times`. One list per time.
  std::vector<std::vector<TagInstance>> TagsAt(const std::vector<double>& times) const;

  // The region the backends trace: render.region, kDefault read as kFull.
  scenes::RenderRegion region() const { return region_; }
  // The rectangles to trace for a frame seen from `sample_poses` (one per
  // sample, or one) at `sample_times` (the same count, or one): the
  // camera's whole window for region full; the tag windows (tag_windows.h,
  // TagWindows) around the tags where they are then for tags.
  std::vector<PixelWindow> Windows(const std::vector<geometry::Rigid3d>& sample_poses,
                                   const std::vector<double>& sample_times) const;
  const TagWindowOptions& tag_window_options() const { return tag_window_options_; }

  // Films -> frame: image development (Develop) of each window's film,
  // seeded by the frame index and keyed by the window's place in the image,
  // composed into the area's image, with the timings. `threads` 0 = all cores.
  RenderedFrame Finish(int frame, const geometry::Rigid3d& nav_from_camera,
                       std::vector<PixelWindow> windows, std::vector<Film> films, double render_ms,
                       int threads) const;

  // The frame's sidecar: pose, intrinsics, each tag's analytic pixels,
  // whether it is in view and whether the scene hides it (docs/renderer.md),
  // every tag where it is at the frame's time.
  // `files` maps a role ("image", "depth", "mask") to a file name.
  nlohmann::json Sidecar(const RenderedFrame& frame,
                         const std::vector<std::pair<std::string, std::string>>& files) const;

 private:
  scenes::Scenario scenario_;
  scenes::CameraModel model_;
  std::unique_ptr<TabulatedCamera> camera_;
  std::shared_ptr<const SceneMesh> mesh_;
  SunSkyOptions sun_sky_;
  scenes::RenderRegion region_ = scenes::RenderRegion::kFull;
  TagWindowOptions tag_window_options_;
  NormalizedBounds area_bounds_;      // the area's normalised bounds, for the tag windows
  scenes::GimbalTrack gimbal_track_;  // a gimbal's true angles over the flight (camera_pose.h)
};

}  // namespace geoloc::renderer
