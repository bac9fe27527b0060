#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "osmesa_scene.h"

namespace geoloc::renderer {

void BuildShadowMap(OsmesaScene& sc, OsmesaContext& context, int shadow_map_px, double offset_m) {
  OsmesaScene::ShadowMap& m = sc.shadow;
  m.s = sc.sun.normalized();
  const Eigen::Vector3d helper =
      std::abs(m.s.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  m.e1 = m.s.cross(helper).normalized();
  m.e2 = m.s.cross(m.e1);
  double a_lo = INFINITY, a_hi = -INFINITY, b_lo = INFINITY, b_hi = -INFINITY;
  double d_lo = INFINITY, d_hi = -INFINITY;
  const size_t tris = sc.caster.size();
  for (size_t i = 0; i < tris; ++i) {
    if (!sc.caster[i]) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Map<const Eigen::Vector3d> p(&sc.p[9 * i + 3 * k]);
      a_lo = std::min(a_lo, m.e1.dot(p));
      a_hi = std::max(a_hi, m.e1.dot(p));
      b_lo = std::min(b_lo, m.e2.dot(p));
      b_hi = std::max(b_hi, m.e2.dot(p));
      d_lo = std::min(d_lo, m.s.dot(p));
      d_hi = std::max(d_hi, m.s.dot(p));
    }
  }
  m.size = std::min({shadow_map_px, context.max_width(), context.max_height()});
  const double pad = 0.01 + 0.01 * std::max(a_hi - a_lo, b_hi - b_lo);
  m.texel_m = (std::max(a_hi - a_lo, b_hi - b_lo) + 2.0 * pad) / m.size;
  m.a0 = 0.5 * (a_lo + a_hi) - 0.5 * m.size * m.texel_m;
  m.b0 = 0.5 * (b_lo + b_hi) - 0.5 * m.size * m.texel_m;
  const double top_d = d_hi + 1.0;  // the map's eye plane, beyond every caster towards the sun
  const double depth_range = top_d - d_lo + 1.0;
  // The ray tracer's shadow rays start offset_m off the surface; here the
  // bias also covers a texel's worth of slope and the depth quantisation.
  m.bias_m = offset_m + 2.0 * m.texel_m + depth_range * 1e-6;

  // Eye coordinates: x along e1, y along e2 from the map's centre, looking
  // down -z from the plane s . p = top_d.
  std::vector<float> xyz;
  for (size_t i = 0; i < tris; ++i) {
    if (!sc.caster[i]) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Map<const Eigen::Vector3d> p(&sc.p[9 * i + 3 * k]);
      xyz.push_back(static_cast<float>(m.e1.dot(p) - (m.a0 + 0.5 * m.size * m.texel_m)));
      xyz.push_back(static_cast<float>(m.e2.dot(p) - (m.b0 + 0.5 * m.size * m.texel_m)));
      xyz.push_back(static_cast<float>(-(top_d - m.s.dot(p))));
    }
  }
  std::vector<float> colour(static_cast<size_t>(m.size) * m.size * 4);
  std::vector<float> depth(static_cast<size_t>(m.size) * m.size);
  context.MakeCurrent(colour.data(), m.size, m.size);
  glViewport(0, 0, m.size, m.size);
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const double half = 0.5 * m.size * m.texel_m;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(-half, half, -half, half, 0.0, depth_range);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glEnableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, xyz.data());
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(xyz.size() / 3));
  glFinish();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, m.size, m.size, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    throw OsmesaError(
        OsmesaErrorMessage("GL error " + std::to_string(e) + " while drawing the shadow map."));
  }
  context.Park();  // `colour` goes away with this function
  // glReadPixels rows run bottom up: row 0 is the map's b0 edge, as `top` is.
  m.top.resize(depth.size());
  for (size_t i = 0; i < depth.size(); ++i) {
    m.top[i] = depth[i] >= 1.0f ? -std::numeric_limits<float>::infinity()
                                : static_cast<float>(top_d - depth[i] * depth_range);
  }
  m.enabled = true;
}

bool ShadowMask(OsmesaScene& sc, const OsmesaView& view, const geometry::Rigid3d& nav_from_camera,
                int threads) {
  const OsmesaScene::ShadowMap& m = sc.shadow;
  sc.shadowed.assign(static_cast<size_t>(view.width) * view.height, 0);
  std::mutex box_mutex;
  PixelBox box{view.width, view.height, 0, 0};
  // The pinhole pixel's surface point is p = o + R (xn z, yn z, z), its ray
  // through the pixel centre at the rasterised depth z; its map coordinates
  // and height along the sun are affine in that camera point, so fold the
  // pose into three rows once: q . (xn z, yn z, z) + q0.
  const Eigen::Matrix3d& R_nav_from_camera = nav_from_camera.rotation;
  const Eigen::Vector3d qa = R_nav_from_camera.transpose() * m.e1 / m.texel_m;
  const Eigen::Vector3d qb = R_nav_from_camera.transpose() * m.e2 / m.texel_m;
  const Eigen::Vector3d qs = R_nav_from_camera.transpose() * m.s;
  const double qa0 = (m.e1.dot(nav_from_camera.translation) - m.a0) / m.texel_m;
  const double qb0 = (m.e2.dot(nav_from_camera.translation) - m.b0) / m.texel_m;
  const double qs0 = m.s.dot(nav_from_camera.translation) + m.bias_m;
  tbb::task_arena arena(OsmesaThreadCount(threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, view.height, 16), [&](const tbb::blocked_range<int>& r) {
          PixelBox local{view.width, view.height, 0, 0};
          for (int y = r.begin(); y < r.end(); ++y) {
            const double yn = (y - view.cy) / view.fy;
            for (int x = 0; x < view.width; ++x) {
              const size_t i = static_cast<size_t>(y) * view.width + x;
              const double z = sc.depth[i];
              if (!std::isfinite(z)) continue;
              const double xc = (x - view.cx) / view.fx * z, yc = yn * z;
              const double a = qa.x() * xc + qa.y() * yc + qa.z() * z + qa0;
              const double b = qb.x() * xc + qb.y() * yc + qb.z() * z + qb0;
              if (!(a >= 0.0 && b >= 0.0 && a < m.size && b < m.size))
                continue;  // beside the casters
              const float top = m.top[static_cast<size_t>(b) * m.size + static_cast<size_t>(a)];
              if (top > qs.x() * xc + qs.y() * yc + qs.z() * z + qs0) {
                sc.shadowed[i] = 1;
                local.x0 = std::min(local.x0, x);
                local.x1 = std::max(local.x1, x + 1);
                local.y0 = std::min(local.y0, y);
                local.y1 = std::max(local.y1, y + 1);
              }
            }
          }
          if (local.x0 >= local.x1) return;
          const std::lock_guard<std::mutex> lock(box_mutex);
          box.x0 = std::min(box.x0, local.x0);
          box.x1 = std::max(box.x1, local.x1);
          box.y0 = std::min(box.y0, local.y0);
          box.y1 = std::max(box.y1, local.y1);
        });
  });
  sc.shadowed_box = box;
  return box.x0 < box.x1;
}

}  // namespace geoloc::renderer
