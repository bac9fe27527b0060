#include <GL/gl.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "osmesa_scene.h"

namespace geoloc::renderer {

int OsmesaThreadCount(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

void DrawView(OsmesaScene& sc, OsmesaContext& context, const OsmesaView& view,
              const geometry::Rigid3d& nav_from_camera, int max_tile_px, int threads) {
  const size_t tris = sc.normal.size() / 3;
  tbb::task_arena arena(OsmesaThreadCount(threads));
  // Vertices in GL eye coordinates (x right, y up, looking down -z):
  // (x_c, -y_c, -z_c) of the OpenCV camera frame; colours from SunSky.
  const Eigen::Matrix3d R_camera_from_nav = nav_from_camera.rotation.transpose();
  const Eigen::Vector3d o = nav_from_camera.translation;
  double nearest = std::numeric_limits<double>::infinity();
  double farthest = 0.0;
  for (size_t i = 0; i < tris; ++i) {
    const double* b = &sc.box[6 * i];
    double d2 = 0.0, f2 = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double lo = b[c] - o[c], hi = o[c] - b[3 + c];
      const double out = std::max({lo, hi, 0.0});
      d2 += out * out;
      const double far_c = std::max(std::abs(b[c] - o[c]), std::abs(b[3 + c] - o[c]));
      f2 += far_c * far_c;
    }
    nearest = std::min(nearest, d2);
    farthest = std::max(farthest, f2);
  }
  const double far_m = 1.01 * std::sqrt(farthest) + 1.0;
  const double near_m = std::max({kNearFraction * std::sqrt(nearest), kMinNearOfFar * far_m, 1e-4});
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, tris, 4096), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t i = r.begin(); i < r.end(); ++i) {
            const Eigen::Map<const Eigen::Vector3d> n(&sc.normal[3 * i]);
            const Eigen::Map<const Eigen::Vector3d> p0(&sc.p[9 * i]);
            // The normal that faces the camera (the ray tracer's flip).
            const double side = (p0 - o).dot(n) > 0.0 ? -1.0 : 1.0;
            const double cosine = side * n.dot(sc.sun);
            const bool lit = cosine > 0.0 && sc.e_sun > 0.0;
            const float irradiance = static_cast<float>((lit ? sc.e_sun * cosine : 0.0) + sc.e_sky);
            for (int k = 0; k < 3; ++k) {
              const Eigen::Vector3d q =
                  R_camera_from_nav * (Eigen::Map<const Eigen::Vector3d>(&sc.p[9 * i + 3 * k]) - o);
              float* xyz = &sc.xyz[9 * i + 3 * k];
              xyz[0] = static_cast<float>(q.x());
              xyz[1] = static_cast<float>(-q.y());
              xyz[2] = static_cast<float>(-q.z());
              float* c = &sc.rgba[12 * i + 4 * k];
              for (int ch = 0; ch < 3; ++ch) {
                c[ch] = sc.factor[3 * i + ch] * irradiance / kRadianceScale;
              }
              c[3] = sc.tag_code[i];
              if (sc.shadow.enabled) {  // the same surface in shadow: sky light only
                float* d = &sc.rgba_sky[12 * i + 4 * k];
                for (int ch = 0; ch < 3; ++ch) {
                  d[ch] = sc.factor[3 * i + ch] * static_cast<float>(sc.e_sky) / kRadianceScale;
                }
                d[3] = sc.tag_code[i];
              }
            }
          }
        });
  });

  // Pass 0 writes every pixel of both (its tiles cover the view).
  sc.image.resize(static_cast<size_t>(view.width) * view.height * 4);
  sc.depth.resize(static_cast<size_t>(view.width) * view.height);
  const int tile = max_tile_px;
  const int max_w = std::min(tile, context.max_width());
  const int max_h = std::min(tile, context.max_height());
  // Pass 0: the full light, with depth; pass 1 (only when the shadow map
  // puts some pixel in shadow): sky light only, for those pixels.
  const auto draw_pass = [&](int pass) {
    for (int ty0 = 0; ty0 < view.height; ty0 += max_h) {
      for (int tx0 = 0; tx0 < view.width; tx0 += max_w) {
        const int tw = std::min(max_w, view.width - tx0);
        const int th = std::min(max_h, view.height - ty0);
        // Pass 1 draws only the shadowed pixels' box (rows r0..r1, columns
        // c0..c1 of this tile), by GL's scissor.
        const PixelBox& box = sc.shadowed_box;
        const int c0 = pass == 0 ? 0 : std::max(0, box.x0 - tx0);
        const int c1 = pass == 0 ? tw : std::min(tw, box.x1 - tx0);
        const int r0 = pass == 0 ? 0 : std::max(0, box.y0 - ty0);
        const int r1 = pass == 0 ? th : std::min(th, box.y1 - ty0);
        if (c0 >= c1 || r0 >= r1) continue;
        // The colour buffer stays current between draws and frames:
        // switching llvmpipe to another buffer size and back makes it
        // reallocate its framebuffer, which cost most of a frame in fresh
        // pages. So the buffer is sized once for the largest tile and only
        // leaves (Park) before it grows or goes away.
        const size_t largest = static_cast<size_t>(max_w) * max_h;
        if (sc.tile.size() < 4 * largest) {
          context.Park();
          sc.tile.resize(4 * largest);
        }
        sc.tile_depth.resize(static_cast<size_t>(tw) * th);
        context.MakeCurrent(sc.tile.data(), tw, th);
        glViewport(0, 0, tw, th);
        glDisable(GL_LIGHTING);
        glDisable(GL_CULL_FACE);
        glDisable(GL_BLEND);
        glDisable(GL_DITHER);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LEQUAL);
        glShadeModel(GL_FLAT);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
        {
          const float sky = static_cast<float>(sc.sky) / kRadianceScale;
          glClearColor(sky, sky, sky, 0.0f);
          glClearDepth(1.0);
          if (pass == 0) {
            glDisable(GL_SCISSOR_TEST);
          } else {
            glEnable(GL_SCISSOR_TEST);
            glScissor(c0, th - r1, c1 - c0, r1 - r0);  // GL rows run bottom up
          }
          glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
          // OpenCV intrinsics -> GL projection (docs/renderer.md): pixel
          // centre (u, v) is window (u + 0.5, H - 0.5 - v).
          const double fx = view.fx, fy = view.fy;
          const double cx = view.cx - tx0, cy = view.cy - ty0;
          const double w = tw, h = th, nr = near_m, fr = far_m;
          GLdouble m[16] = {0};
          m[0] = 2.0 * fx / w;
          m[8] = 1.0 - 2.0 * (cx + 0.5) / w;
          m[5] = 2.0 * fy / h;
          m[9] = 2.0 * (cy + 0.5) / h - 1.0;
          m[10] = -(fr + nr) / (fr - nr);
          m[14] = -2.0 * fr * nr / (fr - nr);
          m[11] = -1.0;
          glMatrixMode(GL_PROJECTION);
          glLoadMatrixd(m);
          glMatrixMode(GL_MODELVIEW);
          glLoadIdentity();
          glEnableClientState(GL_VERTEX_ARRAY);
          glEnableClientState(GL_COLOR_ARRAY);
          glEnableClientState(GL_TEXTURE_COORD_ARRAY);
          glVertexPointer(3, GL_FLOAT, 0, sc.xyz.data());
          glColorPointer(4, GL_FLOAT, 0, pass == 0 ? sc.rgba.data() : sc.rgba_sky.data());
          glTexCoordPointer(2, GL_FLOAT, 0, sc.uv.data());
          for (const OsmesaScene::Batch& b : sc.batches) {
            if (b.texture) {
              glEnable(GL_TEXTURE_2D);
              glBindTexture(GL_TEXTURE_2D, b.texture);
            } else {
              glDisable(GL_TEXTURE_2D);
            }
            // Tags lie kTagLiftM above the ground: keep them in front of it
            // whatever the depth buffer's resolution.
            if (b.tag) {
              glEnable(GL_POLYGON_OFFSET_FILL);
              glPolygonOffset(-1.0f, -4.0f);
            } else {
              glDisable(GL_POLYGON_OFFSET_FILL);
            }
            glDrawArrays(GL_TRIANGLES, static_cast<GLint>(3 * b.first),
                         static_cast<GLsizei>(3 * b.count));
          }
          glDisable(GL_POLYGON_OFFSET_FILL);
          glFinish();
          glPixelStorei(GL_PACK_ALIGNMENT, 1);
          glReadPixels(0, 0, tw, th, GL_DEPTH_COMPONENT, GL_FLOAT, sc.tile_depth.data());
          if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
            throw OsmesaError(
                OsmesaErrorMessage("GL error " + std::to_string(e) + " while drawing."));
          }
          glDisable(GL_SCISSOR_TEST);
          std::vector<float>& image = pass == 0 ? sc.image : sc.image_sky;
          for (int y = r0; y < r1; ++y) {
            std::copy_n(&sc.tile[(static_cast<size_t>(y) * tw + c0) * 4], 4 * (c1 - c0),
                        &image[(static_cast<size_t>(ty0 + y) * view.width + tx0 + c0) * 4]);
            if (pass != 0) continue;
            const float* dr =
                &sc.tile_depth[static_cast<size_t>(th - 1 - y) * tw];  // GL: bottom up
            float* out = &sc.depth[static_cast<size_t>(ty0 + y) * view.width + tx0];
            for (int x = 0; x < tw; ++x) {
              const double d = dr[x];
              out[x] = d >= 1.0 ? std::numeric_limits<float>::infinity()
                                : static_cast<float>(2.0 * fr * nr /
                                                     ((fr + nr) - (2.0 * d - 1.0) * (fr - nr)));
            }
          }
        }
      }
    }
  };
  draw_pass(0);
  if (sc.shadow.enabled && ShadowMask(sc, view, nav_from_camera, threads)) {
    sc.image_sky.resize(sc.image.size());
    draw_pass(1);
    const PixelBox& box = sc.shadowed_box;
    for (int y = box.y0; y < box.y1; ++y) {
      for (int x = box.x0; x < box.x1; ++x) {
        const size_t i = static_cast<size_t>(y) * view.width + x;
        if (sc.shadowed[i]) std::copy_n(&sc.image_sky[4 * i], 3, &sc.image[4 * i]);
      }
    }
  }
}

void ResolveView(const OsmesaScene& sc, const OsmesaView& view, const TabulatedCamera& cam,
                 Film& film, int threads) {
  const int width = cam.window().width;
  const int height = cam.window().height;
  const int central = cam.central_sample();
  tbb::task_arena arena(OsmesaThreadCount(threads));
  const float scale = kRadianceScale;
  const int codes = sc.tag_count + 1;
  const auto tag_of = [&](size_t px) {
    const int t = static_cast<int>(std::lround(sc.image[4 * px + 3] * codes)) - 1;
    return t >= 0 && t < sc.tag_count ? t : -1;
  };
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& r) {
      for (int y = r.begin(); y < r.end(); ++y) {
        for (int x = 0; x < width; ++x) {
          for (const int s : view.samples) {
            size_t nearest = 0;
            Rgb value;
            if (view.aligned) {
              const int px = view.n * x + (view.samples.size() == 1 ? 0 : s % view.n);
              const int py = view.n * y + (view.samples.size() == 1 ? 0 : s / view.n);
              nearest = static_cast<size_t>(py) * view.width + px;
              const float* c = &sc.image[4 * nearest];
              value = Rgb(c[0], c[1], c[2]);
            } else {
              const CameraRay& ray = cam.Ray(x, y, s);
              const double u = view.fx * ray.x + view.cx;
              const double v = view.fy * ray.y + view.cy;
              const double fu = std::floor(u), fv = std::floor(v);
              const float au = static_cast<float>(u - fu), av = static_cast<float>(v - fv);
              const int u0 = std::clamp(static_cast<int>(fu), 0, view.width - 1);
              const int v0 = std::clamp(static_cast<int>(fv), 0, view.height - 1);
              const int u1 = std::min(u0 + 1, view.width - 1);
              const int v1 = std::min(v0 + 1, view.height - 1);
              const auto at = [&](int uu, int vv) {
                const float* c = &sc.image[4 * (static_cast<size_t>(vv) * view.width + uu)];
                return Rgb(c[0], c[1], c[2]);
              };
              value = (at(u0, v0) * (1.0f - au) + at(u1, v0) * au) * (1.0f - av) +
                      (at(u0, v1) * (1.0f - au) + at(u1, v1) * au) * av;
              const int un = std::clamp(static_cast<int>(std::lround(u)), 0, view.width - 1);
              const int vn = std::clamp(static_cast<int>(std::lround(v)), 0, view.height - 1);
              nearest = static_cast<size_t>(vn) * view.width + un;
            }
            film.Add(x, y, value * scale);
            if (s == central) film.SetCentral(x, y, sc.depth[nearest], tag_of(nearest));
          }
        }
      }
    });
  });
}

}  // namespace geoloc::renderer
