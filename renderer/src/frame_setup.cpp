#include "geoloc/renderer/frame_setup.h"

#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/enum_names.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::renderer {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Px(const ProjectedPoint& p) {
  if (!p.in_front) return nullptr;
  return {p.px.x(), p.px.y()};
}

const scenes::CameraIntrinsics& CheckedIntrinsics(const scenes::Scenario& s) {
  if (const std::string bad = s.Check(); !bad.empty()) {
    throw WorldError((s.source_path.empty() ? std::string("<scenario>") : s.source_path) + ": " +
                     bad);
  }
  return s.camera.intrinsics;
}

}  // namespace

TagProjection ProjectTag(const scenes::CameraModel& camera,
                         const geometry::Rigid3d& nav_from_camera, const TagInstance& tag) {
  const auto project = [&](const Eigen::Vector3d& p_in_nav) {
    ProjectedPoint out;
    if (const auto px = scenes::ProjectFromNav(camera, nav_from_camera, p_in_nav)) {
      out.in_front = true;
      out.px = *px;
      out.in_image = camera.InImage(*px);
    }
    return out;
  };
  TagProjection t;
  t.centre = project(tag.centre_in_nav);
  t.in_view = t.centre.in_image;
  for (int k = 0; k < 4; ++k) {
    t.corners[k] = project(tag.corners_in_nav[k]);
    t.in_view = t.in_view && t.corners[k].in_image;
  }
  return t;
}

DevelopOptions DevelopOptionsFor(const scenes::RenderSpec& r) {
  DevelopOptions o;
  o.exposure = r.exposure;
  o.gamma = r.gamma;
  o.electrons_at_white = r.noise.electrons_at_white;
  o.read_noise_e = r.noise.read_noise_e;
  o.seed = r.seed;
  o.rgb = r.output == scenes::RenderOutput::kRgb;
  return o;
}

FrameSetup::FrameSetup(const scenes::Scenario& scenario, PixelWindow window)
    : scenario_(scenario),
      model_(CheckedIntrinsics(scenario)),
      camera_(std::make_unique<TabulatedCamera>(model_, scenario_.render.spp, window)),
      mesh_(std::make_shared<const SceneMesh>(BuildSceneMesh(scenario_))),
      sun_sky_(SunSkyOptionsFor(scenario_.render)),
      region_(scenario_.render.region == scenes::RenderRegion::kTags ? scenes::RenderRegion::kTags
                                                                     : scenes::RenderRegion::kFull),
      tag_window_options_(TagWindowOptionsFor(scenario_)),
      gimbal_track_(scenario_) {
  if (region_ == scenes::RenderRegion::kTags) {
    if (const std::string bad = tag_window_options_.Check(); !bad.empty()) {
      throw WorldError(
          (scenario_.source_path.empty() ? std::string("<scenario>") : scenario_.source_path) +
          ": render.region: tags: " + bad);
    }
    area_bounds_ = ImageNormalizedBounds(model_, camera_->window());
  }
}

std::vector<PixelWindow> FrameSetup::Windows(const std::vector<geometry::Rigid3d>& sample_poses,
                                             const std::vector<double>& sample_times) const {
  if (region_ == scenes::RenderRegion::kFull) return {camera_->window()};
  if (!mesh_->any_moving_tag()) {
    return TagWindows(model_, area_bounds_, camera_->window(), sample_poses, mesh_->tags,
                      tag_window_options_);
  }
  return TagWindows(model_, area_bounds_, camera_->window(), sample_poses, TagsAt(sample_times),
                    tag_window_options_);
}

std::vector<std::vector<TagInstance>> FrameSetup::TagsAt(const std::vector<double>& times) const {
  std::vector<std::vector<TagInstance>> out;
  out.reserve(times.size());
  for (const double t : times) out.push_back(mesh_->TagsAt(t));
  return out;
}

Film WholeFilm(const RenderedFrame& frame) {
  if (frame.region == scenes::RenderRegion::kFull && frame.films.size() == 1) return frame.films[0];
  const bool grey = frame.films.empty() || frame.films[0].grey();
  const int spp = frame.films.empty() ? 1 : frame.films[0].samples_per_pixel();
  Film whole(frame.area.width, frame.area.height, spp, grey);
  for (size_t i = 0; i < frame.films.size(); ++i) {
    whole.CopyFrom(frame.films[i], frame.windows[i].x0 - frame.area.x0,
                   frame.windows[i].y0 - frame.area.y0);
  }
  return whole;
}

geometry::Rigid3d FrameSetup::FramePose(int frame) const {
  return scenes::TruthNavFromCamera(scenario_, gimbal_track_, scenes::FrameTime(scenario_, frame));
}

std::vector<double> FrameSetup::SampleTimes(int frame) const {
  const double t = scenes::FrameTime(scenario_, frame);
  const scenes::RenderSpec& r = scenario_.render;
  if (!r.motion_blur || r.spp == 1) return {t};
  int m = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(r.spp)))) + 1;
  while (std::gcd(m, r.spp) != 1) ++m;
  std::vector<double> times;
  for (int s = 0; s < r.spp; ++s) {
    const int slot = (s * m) % r.spp;
    const double dt = ((slot + 0.5) / r.spp - 0.5) * r.exposure_time_s;
    times.push_back(t + dt);
  }
  return times;
}

std::vector<geometry::Rigid3d> FrameSetup::SamplePoses(int frame) const {
  std::vector<geometry::Rigid3d> poses;
  for (const double t : SampleTimes(frame))
    poses.push_back(scenes::TruthNavFromCamera(scenario_, gimbal_track_, t));
  return poses;
}

RenderedFrame FrameSetup::Finish(int frame, const geometry::Rigid3d& nav_from_camera,
                                 std::vector<PixelWindow> windows, std::vector<Film> films,
                                 double render_ms, int threads) const {
  if (windows.size() != films.size()) {
    throw std::invalid_argument("FrameSetup::Finish: one film per window");
  }
  RenderedFrame out;
  out.frame = frame;
  out.time_s = scenes::FrameTime(scenario_, frame);
  out.nav_from_camera = nav_from_camera;
  out.region = region_;
  out.area = camera_->window();
  out.windows = std::move(windows);
  out.films = std::move(films);
  const auto t0 = std::chrono::steady_clock::now();
  DevelopOptions develop = DevelopOptionsFor(scenario_.render);
  develop.threads = threads;
  if (region_ == scenes::RenderRegion::kFull) {
    out.image = Develop(out.films.at(0), develop, static_cast<std::uint64_t>(frame), out.area.x0,
                        out.area.y0);
  } else {
    std::vector<ImageU8> images;
    for (size_t i = 0; i < out.films.size(); ++i) {
      images.push_back(Develop(out.films[i], develop, static_cast<std::uint64_t>(frame),
                               out.windows[i].x0, out.windows[i].y0));
    }
    out.image = ComposeWindows(out.area, develop.rgb ? 3 : 1, out.windows, images);
  }
  out.render_ms = render_ms;
  out.develop_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

nlohmann::json FrameSetup::Sidecar(
    const RenderedFrame& frame,
    const std::vector<std::pair<std::string, std::string>>& files) const {
  using nlohmann::json;
  const scenes::CameraIntrinsics& k = model_.intrinsics();
  const scenes::TruthPose truth = scenes::Trajectory(scenario_.flight).At(frame.time_s);
  json j;
  j["format"] = "geoloc-render-frame-1";
  j["scenario"] = scenario_.source_path;
  j["frame"] = frame.frame;
  j["time_s"] = frame.time_s;
  for (const auto& [role, name] : files) j["files"][role] = name;
  const auto window_json = [](const PixelWindow& w) {
    return json{{"x0", w.x0}, {"y0", w.y0}, {"width", w.width}, {"height", w.height}};
  };
  j["window"] = window_json(camera_->window());
  j["region"] = scenes::RenderRegionName(frame.region);
  j["traced_windows"] = json::array();
  for (const PixelWindow& w : frame.windows) j["traced_windows"].push_back(window_json(w));
  j["pixel_convention"] = "opencv: the centre of the top-left pixel is (0, 0)";
  j["intrinsics"] = {{"width_px", k.width_px},
                     {"height_px", k.height_px},
                     {"fx_px", k.fx_px},
                     {"fy_px", k.fy_px},
                     {"cx_px", k.cx_px},
                     {"cy_px", k.cy_px},
                     {"distortion",
                      {{"k1", k.distortion.k1},
                       {"k2", k.distortion.k2},
                       {"p1", k.distortion.p1},
                       {"p2", k.distortion.p2},
                       {"k3", k.distortion.k3}}}};
  json R = json::array();
  for (int r = 0; r < 3; ++r) {
    R.push_back({frame.nav_from_camera.rotation(r, 0), frame.nav_from_camera.rotation(r, 1),
                 frame.nav_from_camera.rotation(r, 2)});
  }
  j["pose"] = {{"p_in_nav_m", Vec(frame.nav_from_camera.translation)},
               {"v_in_nav_mps", Vec(truth.v_in_nav)},
               {"yaw_deg", geometry::RadToDeg(truth.yaw_rad)},
               {"pitch_deg", geometry::RadToDeg(truth.pitch_rad)},
               {"roll_deg", geometry::RadToDeg(truth.roll_rad)},
               {"R_nav_from_camera", R}};
  const scenes::RenderSpec& r = scenario_.render;
  j["render"] = {{"spp", r.spp},
                 {"seed", r.seed},
                 {"exposure_time_s", r.exposure_time_s},
                 {"motion_blur", r.motion_blur},
                 {"output", r.output == scenes::RenderOutput::kRgb ? "rgb" : "grey"}};
  json tags = json::array();
  for (const TagInstance& tag : mesh_->TagsAt(frame.time_s)) {
    const TagProjection p = ProjectTag(model_, frame.nav_from_camera, tag);
    json corners = json::array();
    json corners_in_image = json::array();
    for (const ProjectedPoint& c : p.corners) {
      corners.push_back(Px(c));
      corners_in_image.push_back(c.in_image);
    }
    // Line of sight to the centre: is anything in the way?
    bool occluded = false;
    if (p.centre.in_front) {
      const Eigen::Vector3d to = tag.centre_in_nav - frame.nav_from_camera.translation;
      occluded = mesh_->Occluded(frame.nav_from_camera.translation, to, 1.0 - 1e-4, frame.time_s);
    }
    json corners_nav = json::array();
    for (const Eigen::Vector3d& c : tag.corners_in_nav) corners_nav.push_back(Vec(c));
    tags.push_back({{"index", tag.index},
                    {"family", tag.spec.family},
                    {"id", tag.spec.id},
                    {"role", scenes::TagRoleName(tag.spec.role)},
                    {"size_m", tag.spec.size_m},
                    {"centre_in_nav_m", Vec(tag.centre_in_nav)},
                    {"corners_in_nav_m", corners_nav},
                    {"centre_px", Px(p.centre)},
                    {"corners_px", corners},
                    {"centre_in_image", p.centre.in_image},
                    {"corners_in_image", corners_in_image},
                    {"in_view", p.in_view},
                    {"occluded", occluded}});
    // A moving target's tag: the target it rides, so a reader knows the
    // centre above is where it is at this frame's time.
    if (tag.moves()) tags.back()["rides"] = tag.rides->name;
  }
  j["tags"] = tags;
  return j;
}

}  // namespace geoloc::renderer
