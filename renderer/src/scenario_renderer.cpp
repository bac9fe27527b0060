#include "geoloc/renderer/scenario_renderer.h"

#include <chrono>
#include <cmath>
#include <numeric>

#include "geoloc/estimator/rotation.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::renderer {
namespace {

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

Eigen::Matrix3d BodyFromCamera(const scenes::Scenario& s) {
  const auto mount = s.camera.mount == scenes::CameraMountKind::kForward
                         ? estimator::CameraMount::kForward
                         : estimator::CameraMount::kSide;
  return estimator::RotationBodyFromCamera(mount, estimator::DegToRad(s.camera.depression_deg));
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Px(const ProjectedPoint& p) {
  if (!p.in_front) return nullptr;
  return {p.px.x(), p.px.y()};
}

const char* RoleName(scenes::TagRole role) {
  switch (role) {
    case scenes::TagRole::kGoi:
      return "goi";
    case scenes::TagRole::kTarget:
      return "target";
    case scenes::TagRole::kClutter:
      break;
  }
  return "clutter";
}

const scenes::CameraIntrinsics& CheckedIntrinsics(const scenes::Scenario& s) {
  if (const std::string bad = s.Check(); !bad.empty()) {
    throw WorldError((s.source_path.empty() ? std::string("<scenario>") : s.source_path) + ": " +
                     bad);
  }
  return s.camera.intrinsics;
}

}  // namespace

int FrameCount(const scenes::Scenario& scenario) {
  const scenes::Trajectory trajectory(scenario.flight);
  const double period = 1.0 / scenario.camera.frame_rate_hz;
  return static_cast<int>(std::floor(trajectory.duration_s() / period + 1e-9)) + 1;
}

double FrameTime(const scenes::Scenario& scenario, int frame) {
  return frame / scenario.camera.frame_rate_hz;
}

CameraPose TruthCameraPose(const scenes::Scenario& scenario, double time_s) {
  const scenes::Trajectory trajectory(scenario.flight);
  const scenes::TruthPose truth = trajectory.At(time_s);
  estimator::Attitude attitude;
  attitude.yaw_rad = truth.yaw_rad;
  attitude.pitch_rad = truth.pitch_rad;
  attitude.roll_rad = truth.roll_rad;
  CameraPose pose;
  pose.p_in_nav = truth.p_in_nav;
  pose.R_nav_from_camera = estimator::RotationNavFromBody(attitude) * BodyFromCamera(scenario);
  return pose;
}

std::vector<CameraPose> SamplePoses(const scenes::Scenario& scenario, int frame) {
  const double t = FrameTime(scenario, frame);
  const scenes::RenderSpec& r = scenario.render;
  if (!r.motion_blur || r.spp == 1) return {TruthCameraPose(scenario, t)};
  int m = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(r.spp)))) + 1;
  while (std::gcd(m, r.spp) != 1) ++m;
  std::vector<CameraPose> poses;
  for (int s = 0; s < r.spp; ++s) {
    const int slot = (s * m) % r.spp;
    const double dt = ((slot + 0.5) / r.spp - 0.5) * r.exposure_time_s;
    poses.push_back(TruthCameraPose(scenario, t + dt));
  }
  return poses;
}

TagProjection ProjectTag(const scenes::CameraModel& camera, const CameraPose& pose,
                         const TagInstance& tag) {
  const auto project = [&](const Eigen::Vector3d& p_in_nav) {
    ProjectedPoint out;
    const Eigen::Vector3d p_in_camera =
        pose.R_nav_from_camera.transpose() * (p_in_nav - pose.p_in_nav);
    if (const auto px = camera.Project(p_in_camera)) {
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

SunSkyOptions SunSkyOptionsFor(const scenes::RenderSpec& r) {
  SunSkyOptions o;
  o.sun_azimuth_deg = r.sun_azimuth_deg;
  o.sun_elevation_deg = r.sun_elevation_deg;
  o.sun_irradiance = r.sun_irradiance;
  o.sky_ambient = r.sky_ambient;
  o.shadows = r.shadows;
  return o;
}

SensorOptions SensorOptionsFor(const scenes::RenderSpec& r) {
  SensorOptions o;
  o.exposure = r.exposure;
  o.gamma = r.gamma;
  o.electrons_at_white = r.noise.electrons_at_white;
  o.read_noise_e = r.noise.read_noise_e;
  o.seed = r.seed;
  o.rgb = r.output == scenes::RenderOutput::kRgb;
  return o;
}

ScenarioRenderer::ScenarioRenderer(const scenes::Scenario& scenario, int threads,
                                   PixelWindow window)
    : scenario_(scenario), threads_(threads), model_(CheckedIntrinsics(scenario)) {
  world_ = std::make_unique<World>(device_, scenario_);
  camera_ = std::make_unique<TabulatedCamera>(model_, scenario_.render.spp, window);
  integrator_ = std::make_unique<SunSkyIntegrator>(SunSkyOptionsFor(scenario_.render));
  RenderOptions options;
  options.threads = threads;
  renderer_ = std::make_unique<Renderer>(*world_, *camera_, *integrator_, options);
}

RenderedFrame ScenarioRenderer::Render(int frame) const {
  RenderedFrame out;
  out.frame = frame;
  out.time_s = FrameTime(scenario_, frame);
  out.pose = TruthCameraPose(scenario_, out.time_s);
  const auto t0 = std::chrono::steady_clock::now();
  out.film = renderer_->Render(SamplePoses(scenario_, frame));
  const auto t1 = std::chrono::steady_clock::now();
  SensorOptions sensor = SensorOptionsFor(scenario_.render);
  sensor.threads = threads_;
  out.image = Develop(out.film, sensor, static_cast<std::uint64_t>(frame));
  const auto t2 = std::chrono::steady_clock::now();
  out.render_ms = Ms(t0, t1);
  out.develop_ms = Ms(t1, t2);
  return out;
}

RenderedFrame ScenarioRenderer::RenderAt(const CameraPose& pose, int frame) const {
  RenderedFrame out;
  out.frame = frame;
  out.time_s = FrameTime(scenario_, frame);
  out.pose = pose;
  const auto t0 = std::chrono::steady_clock::now();
  out.film = renderer_->Render({pose});
  const auto t1 = std::chrono::steady_clock::now();
  SensorOptions sensor = SensorOptionsFor(scenario_.render);
  sensor.threads = threads_;
  out.image = Develop(out.film, sensor, static_cast<std::uint64_t>(frame));
  out.render_ms = Ms(t0, t1);
  out.develop_ms = Ms(t1, std::chrono::steady_clock::now());
  return out;
}

nlohmann::json ScenarioRenderer::Sidecar(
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
  const PixelWindow& w = camera_->window();
  j["window"] = {{"x0", w.x0}, {"y0", w.y0}, {"width", w.width}, {"height", w.height}};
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
    R.push_back({frame.pose.R_nav_from_camera(r, 0), frame.pose.R_nav_from_camera(r, 1),
                 frame.pose.R_nav_from_camera(r, 2)});
  }
  j["pose"] = {{"p_in_nav_m", Vec(frame.pose.p_in_nav)},
               {"v_in_nav_mps", Vec(truth.v_in_nav)},
               {"yaw_deg", estimator::RadToDeg(truth.yaw_rad)},
               {"pitch_deg", estimator::RadToDeg(truth.pitch_rad)},
               {"roll_deg", estimator::RadToDeg(truth.roll_rad)},
               {"R_nav_from_camera", R}};
  const scenes::RenderSpec& r = scenario_.render;
  j["render"] = {{"spp", r.spp},
                 {"seed", r.seed},
                 {"exposure_time_s", r.exposure_time_s},
                 {"motion_blur", r.motion_blur},
                 {"output", r.output == scenes::RenderOutput::kRgb ? "rgb" : "grey"}};
  json tags = json::array();
  for (const TagInstance& tag : world_->tags()) {
    const TagProjection p = ProjectTag(model_, frame.pose, tag);
    json corners = json::array();
    json corners_in_image = json::array();
    for (const ProjectedPoint& c : p.corners) {
      corners.push_back(Px(c));
      corners_in_image.push_back(c.in_image);
    }
    // Line of sight to the centre: is anything in the way?
    bool occluded = false;
    if (p.centre.in_front) {
      const Eigen::Vector3d to = tag.centre_in_nav - frame.pose.p_in_nav;
      occluded = world_->Occluded(frame.pose.p_in_nav, to, 1.0 - 1e-4);
    }
    json corners_nav = json::array();
    for (const Eigen::Vector3d& c : tag.corners_in_nav) corners_nav.push_back(Vec(c));
    tags.push_back({{"index", tag.index},
                    {"family", tag.spec.family},
                    {"id", tag.spec.id},
                    {"role", RoleName(tag.spec.role)},
                    {"size_m", tag.spec.size_m},
                    {"centre_in_nav_m", Vec(tag.centre_in_nav)},
                    {"corners_in_nav_m", corners_nav},
                    {"centre_px", Px(p.centre)},
                    {"corners_px", corners},
                    {"centre_in_image", p.centre.in_image},
                    {"corners_in_image", corners_in_image},
                    {"in_view", p.in_view},
                    {"occluded", occluded}});
  }
  j["tags"] = tags;
  return j;
}

}  // namespace geoloc::renderer
