#include "geoloc/renderer/tag_view.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "geoloc/scenes/camera_pose.h"

namespace geoloc::renderer {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

TagView RenderTagView(const TagViewCase& c) {
  TagView view;
  scenes::Scenario& s = view.scenario;
  s.name = "tag-view";
  const double f = c.tag_px * c.slant_range_m / c.tag_size_m;
  scenes::CameraIntrinsics& k = s.camera.intrinsics;
  const double half_w = f * (std::abs(c.offset.x()) + 0.1) + 2.0 * c.tag_px;
  const double half_h = f * (std::abs(c.offset.y()) + 0.1) + 2.0 * c.tag_px;
  k.width_px = 2 * static_cast<int>(std::ceil(half_w));
  k.height_px = 2 * static_cast<int>(std::ceil(half_h));
  k.fx_px = f;
  k.fy_px = f;
  k.cx_px = 0.5 * (k.width_px - 1);
  k.cy_px = 0.5 * (k.height_px - 1);
  if (c.distortion) k.distortion = scenes::Distortion{-0.15, 0.05, 1e-3, -1.5e-3, 0.0};

  s.has_world = true;
  s.world.ground.texture = c.ground_texture;
  s.world.ground.texture_size_m = 6.0;
  scenes::TagSpec tag;
  tag.family = c.family;
  tag.id = c.id;
  tag.size_m = c.tag_size_m;
  tag.yaw_deg = c.tag_yaw_deg;
  s.world.tags.push_back(tag);
  s.has_render = true;
  s.render.spp = c.spp;
  s.render.seed = c.seed;
  s.render.noise.electrons_at_white = c.electrons_at_white;
  s.render.noise.read_noise_e = c.read_noise_e;
  s.render.gamma = c.gamma;

  // Camera: the line of sight l reaches the tag at normalised position `offset`.
  const double d = c.depression_deg * kPi / 180.0;
  const double a = c.azimuth_deg * kPi / 180.0;
  const Eigen::Vector3d l(std::cos(d) * std::cos(a), std::cos(d) * std::sin(a), std::sin(d));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(l).normalized();
  Eigen::Matrix3d base;
  base.col(0) = x;
  base.col(1) = l.cross(x);
  base.col(2) = l;
  const Eigen::Vector3d d_c = Eigen::Vector3d(c.offset.x(), c.offset.y(), 1.0).normalized();
  const Eigen::Matrix3d q =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d_c).toRotationMatrix();
  const Eigen::Vector3d tag_centre(0.0, 0.0, -kTagLiftM);
  view.nav_from_camera.translation = tag_centre - c.slant_range_m * l;
  view.nav_from_camera.rotation = base * q.transpose();

  // Window: around the whole printed tag, with a margin.
  const scenes::CameraModel model(k);
  const double half_print =
      0.5 * c.tag_size_m * 10.0 / 8.0 * 1.5;  // any yaw, tag36h11-like margins
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (int i = 0; i < 4; ++i) {
    const double sx = (i & 1) ? 1.0 : -1.0, sy = (i & 2) ? 1.0 : -1.0;
    const Eigen::Vector3d p = tag_centre + Eigen::Vector3d(sx * half_print, sy * half_print, 0.0);
    const auto px = scenes::ProjectFromNav(model, view.nav_from_camera, p);
    if (!px) continue;
    u0 = std::min(u0, px->x());
    u1 = std::max(u1, px->x());
    v0 = std::min(v0, px->y());
    v1 = std::max(v1, px->y());
  }
  const int margin = 12;
  view.window.x0 = std::max(0, static_cast<int>(std::floor(u0)) - margin);
  view.window.y0 = std::max(0, static_cast<int>(std::floor(v0)) - margin);
  view.window.width =
      std::min(k.width_px, static_cast<int>(std::ceil(u1)) + margin) - view.window.x0;
  view.window.height =
      std::min(k.height_px, static_cast<int>(std::ceil(v1)) + margin) - view.window.y0;

  const EmbreeFrameRenderer renderer(s, c.threads, view.window);
  const RenderedFrame frame = renderer.RenderAt(view.nav_from_camera, 0);
  view.image = frame.image;
  view.truth = ProjectTag(renderer.camera_model(), view.nav_from_camera, renderer.mesh().tags[0]);
  return view;
}

}  // namespace geoloc::renderer
