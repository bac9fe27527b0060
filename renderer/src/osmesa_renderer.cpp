#include "geoloc/renderer/osmesa_renderer.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

namespace geoloc::renderer {
namespace {

// GL colours carry radiance / kRadianceScale: fixed-function vertex colours
// clamp at 1, and the SunSky radiance of a white surface reaches
// sun_irradiance + sky_ambient (1.15 by default).
constexpr float kRadianceScale = 4.0f;
constexpr int kMarginPx = 2;                  // pinhole image margin around the samples, px
constexpr double kMaxPinholePixels = 48.0e6;  // the pinhole image's size cap, pixels
constexpr double kNearFraction = 0.5;         // near plane at this times the nearest box
constexpr double kMinNearOfFar = 1e-5;        // near >= far * this (depth precision)

double Ms(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

int ThreadCount(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

}  // namespace

std::string OsmesaOptions::Check() const {
  if (llvmpipe_threads < 0) return "llvmpipe_threads must be >= 0 (0 = the renderer's threads)";
  if (!(distortion_oversample >= 0.5 && distortion_oversample <= 4.0)) {
    return "distortion_oversample must be in [0.5, 4]";
  }
  if (max_tile_px < 64) return "max_tile_px must be >= 64";
  if (!(max_anisotropy >= 1.0f)) return "max_anisotropy must be >= 1";
  return "";
}

// A box of pinhole pixels, [x0, x1) x [y0, y1).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The undistorted pinhole image GL draws for a group of samples.
struct OsmesaScenarioRenderer::View {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // OpenCV intrinsics, pinhole pixels
  int width = 0, height = 0;                      // pinhole pixels
  // Aligned (no distortion): sample s of film pixel (x, y) is pinhole pixel
  // (n x + s % n, n y + s / n) for the all-samples view (n = strata per
  // axis), (x, y) for a one-sample view (n = 1). Otherwise a bilinear lookup
  // at (fx x_s + cx, fy y_s + cy), (x_s, y_s) from the ray table.
  bool aligned = false;
  int n = 1;
  std::vector<int> samples;  // the samples this view serves
};

struct OsmesaScenarioRenderer::Scene {
  struct Batch {
    GLuint texture = 0;  // 0 = uniform colour
    bool clamp = false;
    size_t first = 0;  // first triangle
    size_t count = 0;
    bool tag = false;
  };
  // Per triangle, in batch order.
  std::vector<double> p;              // 9: vertices, nav metres (Embree's float positions)
  std::vector<double> normal;         // 3: unit geometric normal
  std::vector<double> box;            // 6: bounding box min xyz, max xyz
  std::vector<float> factor;          // 3: base colour factor (or albedo)
  std::vector<float> tag_code;        // 1: alpha that codes the tag index
  std::vector<float> uv;              // 6: texture coordinates (u right, v down)
  std::vector<unsigned char> caster;  // 1: casts sun shadows (World::shadow_scene)
  std::vector<Batch> batches;         // tags last
  std::vector<GLuint> textures;
  int tag_count = 0;
  Eigen::Vector3d sun = Eigen::Vector3d::Zero();  // towards the sun, NED
  double e_sun = 0.0, e_sky = 0.0, sky = 0.0;
  float anisotropy = 1.0f;

  // Sun shadows: the casters rasterised once along the sun (orthographic),
  // keeping per texel the caster surface nearest the sun; a point is in
  // shadow where a caster lies further towards the sun than the point.
  struct ShadowMap {
    bool enabled = false;
    Eigen::Vector3d e1, e2, s;  // map axes (perpendicular to the sun) and the sun, NED
    double a0 = 0.0, b0 = 0.0;  // map corner along e1, e2, metres
    double texel_m = 0.0;       // texel size, metres
    int size = 0;               // texels per side
    std::vector<float> top;     // per texel (row 0 at b0): the casters' largest s . p, -inf = none
    double bias_m = 0.0;        // a point is shadowed when top > s . p + bias_m
  } shadow;

  View all;                  // every sample at one pose
  std::vector<View> single;  // one view per sample (motion blur)

  // Per frame.
  std::vector<float> xyz;        // 9 per triangle: GL eye coordinates
  std::vector<float> rgba;       // 12 per triangle
  std::vector<float> rgba_sky;   // 12 per triangle: sky light only (shadowed), with shadows
  std::vector<float> image_sky;  // pinhole RGBA in sky light only, when something is shadowed
  std::vector<unsigned char> shadowed;  // pinhole pixels the shadow map puts in shadow
  PixelBox shadowed_box;                // their bounding box (empty: x0 >= x1)
  std::vector<float> tile;
  std::vector<float> tile_depth;
  std::vector<float> image;  // pinhole RGBA, row 0 at the top
  std::vector<float> depth;  // pinhole camera-frame z, metres (+inf = sky)
};

OsmesaScenarioRenderer::OsmesaScenarioRenderer(const scenes::Scenario& scenario, int threads,
                                               PixelWindow window, OsmesaOptions options)
    : reference_(scenario, threads, window), threads_(threads), options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("OsmesaOptions: " + bad);
  }
  const int lp_threads = options_.llvmpipe_threads > 0 ? options_.llvmpipe_threads : threads;
  context_ = std::make_unique<OsmesaContext>(lp_threads);
  scene_ = std::make_unique<Scene>();
  Scene& sc = *scene_;
  const World& world = reference_.world();
  const scenes::RenderSpec& render = reference_.scenario().render;
  {
    const SunSkyIntegrator sunsky(SunSkyOptionsFor(render));
    sc.sun = sunsky.sun_in_nav().cast<double>();
  }
  sc.e_sun = render.sun_irradiance;
  sc.e_sky = render.sky_ambient;
  sc.sky = SunSkyOptionsFor(render).sky_radiance;
  sc.tag_count = static_cast<int>(world.tags().size());
  sc.anisotropy = std::min(options_.max_anisotropy, context_->max_anisotropy());

  // Geometry: the World's Embree triangles (one geometry per surface).
  context_->Park();
  const auto gen_mipmap =
      reinterpret_cast<PFNGLGENERATEMIPMAPPROC>(OSMesaGetProcAddress("glGenerateMipmap"));
  if (!gen_mipmap) {
    throw OsmesaError(OsmesaErrorMessage("the GL driver has no glGenerateMipmap."));
  }
  std::map<const MipTexture*, GLuint> uploaded;
  const auto upload = [&](const MipTexture& t, bool clamp) {
    if (const auto it = uploaded.find(&t); it != uploaded.end()) return it->second;
    const int w = t.width(), h = t.height();
    std::vector<float> texels(static_cast<size_t>(w) * h * 3);
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const Rgb c =
            t.Bilinear(0, (i + 0.5f) / static_cast<float>(w), (j + 0.5f) / static_cast<float>(h));
        float* o = &texels[(static_cast<size_t>(j) * w + i) * 3];
        o[0] = c.r;
        o[1] = c.g;
        o[2] = c.b;
      }
    }
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Row 0 (v = 0, the image's top) is GL's t = 0: texel (i, j) covers
    // [i, i + 1] / w x [j, j + 1] / h in both conventions.
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F_ARB, w, h, 0, GL_RGB, GL_FLOAT, texels.data());
    gen_mipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    const GLint wrap = clamp ? GL_CLAMP_TO_EDGE : GL_REPEAT;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
    if (sc.anisotropy > 1.0f) {
      glTexParameterf(GL_TEXTURE_2D, GL_TEXTURE_MAX_ANISOTROPY_EXT, sc.anisotropy);
    }
    if (glGetError() != GL_NO_ERROR) {
      throw OsmesaError(OsmesaErrorMessage("cannot upload a " + std::to_string(w) + " x " +
                                           std::to_string(h) + " float texture."));
    }
    uploaded[&t] = id;
    sc.textures.push_back(id);
    return id;
  };

  const size_t total = world.triangle_count();
  size_t seen = 0;
  std::vector<unsigned> geoms;
  for (unsigned id = 0; seen < total; ++id) {
    seen += world.surface(id).triangles.size();
    geoms.push_back(id);
  }
  for (const bool tags : {false, true}) {
    for (const unsigned id : geoms) {
      const Surface& s = world.surface(id);
      if ((s.tag_index >= 0) != tags || s.triangles.empty()) continue;
      RTCGeometry g = rtcGetGeometry(world.scene(), id);
      const float* vb =
          static_cast<const float*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_VERTEX, 0));
      const unsigned* ib =
          static_cast<const unsigned*>(rtcGetGeometryBufferData(g, RTC_BUFFER_TYPE_INDEX, 0));
      Scene::Batch batch;
      batch.tag = tags;
      batch.clamp = tags;  // tag prints clamp; ground and glTF textures repeat (world.cpp)
      batch.texture = s.texture ? upload(*s.texture, batch.clamp) : 0;
      batch.first = sc.normal.size() / 3;
      batch.count = s.triangles.size();
      for (size_t f = 0; f < s.triangles.size(); ++f) {
        Eigen::Vector3d v[3];
        for (int k = 0; k < 3; ++k) {
          const float* q = vb + 3 * static_cast<size_t>(ib[3 * f + k]);
          v[k] = Eigen::Vector3d(q[0], q[1], q[2]);
          for (int c = 0; c < 3; ++c) sc.p.push_back(v[k][c]);
        }
        Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
        n = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
        for (int c = 0; c < 3; ++c) sc.normal.push_back(n[c]);
        const Eigen::Vector3d lo = v[0].cwiseMin(v[1]).cwiseMin(v[2]);
        const Eigen::Vector3d hi = v[0].cwiseMax(v[1]).cwiseMax(v[2]);
        for (int c = 0; c < 3; ++c) sc.box.push_back(lo[c]);
        for (int c = 0; c < 3; ++c) sc.box.push_back(hi[c]);
        sc.factor.insert(sc.factor.end(), {s.factor.r, s.factor.g, s.factor.b});
        sc.caster.push_back(s.casts_shadow ? 1 : 0);
        sc.tag_code.push_back(s.tag_index >= 0 ? static_cast<float>(s.tag_index + 1) /
                                                     static_cast<float>(sc.tag_count + 1)
                                               : 0.0f);
        const SurfaceTriangle& t = s.triangles[f];
        sc.uv.insert(sc.uv.end(), {t.uv0[0], t.uv0[1], t.uv0[0] + t.duv1[0], t.uv0[1] + t.duv1[1],
                                   t.uv0[0] + t.duv2[0], t.uv0[1] + t.duv2[1]});
      }
      sc.batches.push_back(batch);
    }
  }
  const size_t tris = sc.normal.size() / 3;
  sc.xyz.resize(9 * tris);
  sc.rgba.resize(12 * tris);
  if (render.shadows && std::find(sc.caster.begin(), sc.caster.end(), 1) != sc.caster.end()) {
    BuildShadowMap(SunSkyOptionsFor(render).shadow_offset_m);
    sc.rgba_sky.resize(12 * tris);
  }

  // Views.
  const TabulatedCamera& cam = reference_.camera();
  const PixelWindow& win = cam.window();
  const scenes::CameraIntrinsics& k = reference_.camera_model().intrinsics();
  const int spp = cam.samples_per_pixel();
  const int n = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
  const bool distorted = !k.distortion.IsZero();
  const auto make_view = [&](const std::vector<int>& samples, int strata) {
    View v;
    v.samples = samples;
    v.n = strata;
    if (!distorted) {
      v.aligned = true;
      v.fx = strata * k.fx_px;
      v.fy = strata * k.fy_px;
      if (samples.size() == 1 && strata == 1) {
        const Eigen::Vector2d o = cam.SampleOffset(samples[0]);
        v.cx = k.cx_px - win.x0 - o.x();
        v.cy = k.cy_px - win.y0 - o.y();
      } else {
        v.cx = strata * (k.cx_px - win.x0 + 0.5) - 0.5;
        v.cy = strata * (k.cy_px - win.y0 + 0.5) - 0.5;
      }
      v.width = strata * win.width;
      v.height = strata * win.height;
      return v;
    }
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (int y = 0; y < win.height; ++y) {
      for (int x = 0; x < win.width; ++x) {
        for (const int s : samples) {
          const CameraRay& r = cam.Ray(x, y, s);
          x0 = std::min(x0, static_cast<double>(r.x));
          x1 = std::max(x1, static_cast<double>(r.x));
          y0 = std::min(y0, static_cast<double>(r.y));
          y1 = std::max(y1, static_cast<double>(r.y));
        }
      }
    }
    double scale = options_.distortion_oversample * strata;
    const auto size = [&](double f, double lo, double hi) {
      return static_cast<int>(std::ceil(scale * f * (hi - lo))) + 2 * kMarginPx + 1;
    };
    while (static_cast<double>(size(k.fx_px, x0, x1)) * size(k.fy_px, y0, y1) > kMaxPinholePixels) {
      scale *= 0.9;
    }
    v.fx = scale * k.fx_px;
    v.fy = scale * k.fy_px;
    v.cx = kMarginPx - v.fx * x0;
    v.cy = kMarginPx - v.fy * y0;
    v.width = size(k.fx_px, x0, x1);
    v.height = size(k.fy_px, y0, y1);
    return v;
  };
  std::vector<int> every(spp);
  for (int s = 0; s < spp; ++s) every[s] = s;
  sc.all = make_view(every, n);
  if (spp > 1 && reference_.scenario().render.motion_blur) {
    for (int s = 0; s < spp; ++s) sc.single.push_back(make_view({s}, 1));
  }
}

void OsmesaScenarioRenderer::BuildShadowMap(double offset_m) {
  Scene& sc = *scene_;
  Scene::ShadowMap& m = sc.shadow;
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
  m.size = std::min({options_.shadow_map_px, context_->max_width(), context_->max_height()});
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
  context_->MakeCurrent(colour.data(), m.size, m.size);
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
  context_->Park();  // `colour` goes away with this function
  // glReadPixels rows run bottom up: row 0 is the map's b0 edge, as `top` is.
  m.top.resize(depth.size());
  for (size_t i = 0; i < depth.size(); ++i) {
    m.top[i] = depth[i] >= 1.0f ? -std::numeric_limits<float>::infinity()
                                : static_cast<float>(top_d - depth[i] * depth_range);
  }
  m.enabled = true;
}

bool OsmesaScenarioRenderer::draws_shadows() const { return scene_->shadow.enabled; }

bool OsmesaScenarioRenderer::ShadowMask(const View& view, const CameraPose& pose) const {
  Scene& sc = *scene_;
  const Scene::ShadowMap& m = sc.shadow;
  sc.shadowed.assign(static_cast<size_t>(view.width) * view.height, 0);
  std::mutex box_mutex;
  PixelBox box{view.width, view.height, 0, 0};
  // The pinhole pixel's surface point is p = o + R (xn z, yn z, z), its ray
  // through the pixel centre at the rasterised depth z; its map coordinates
  // and height along the sun are affine in that camera point, so fold the
  // pose into three rows once: q . (xn z, yn z, z) + q0.
  const Eigen::Matrix3d& r_nc = pose.R_nav_from_camera;
  const Eigen::Vector3d qa = r_nc.transpose() * m.e1 / m.texel_m;
  const Eigen::Vector3d qb = r_nc.transpose() * m.e2 / m.texel_m;
  const Eigen::Vector3d qs = r_nc.transpose() * m.s;
  const double qa0 = (m.e1.dot(pose.p_in_nav) - m.a0) / m.texel_m;
  const double qb0 = (m.e2.dot(pose.p_in_nav) - m.b0) / m.texel_m;
  const double qs0 = m.s.dot(pose.p_in_nav) + m.bias_m;
  tbb::task_arena arena(ThreadCount(threads_));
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

OsmesaScenarioRenderer::~OsmesaScenarioRenderer() {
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

Film OsmesaScenarioRenderer::RenderFilm(const std::vector<CameraPose>& sample_poses) const {
  Scene& sc = *scene_;
  const TabulatedCamera& cam = reference_.camera();
  const int spp = cam.samples_per_pixel();
  if (sample_poses.size() != 1 && static_cast<int>(sample_poses.size()) != spp) {
    throw std::invalid_argument("OsmesaScenarioRenderer: give one pose, or one per sample (" +
                                std::to_string(spp) + ")");
  }
  bool one_pose = true;
  for (const CameraPose& p : sample_poses) {
    one_pose = one_pose && p.p_in_nav == sample_poses[0].p_in_nav &&
               p.R_nav_from_camera == sample_poses[0].R_nav_from_camera;
  }
  if (!one_pose && sc.single.empty()) {
    throw std::invalid_argument(
        "OsmesaScenarioRenderer: one pose per sample needs render.motion_blur");
  }
  const int width = cam.window().width;
  const int height = cam.window().height;
  Film film(width, height, spp);
  const int central = cam.central_sample();
  const size_t tris = sc.normal.size() / 3;
  tbb::task_arena arena(ThreadCount(threads_));

  const auto draw_view = [&](const View& view, const CameraPose& pose) {
    // Vertices in GL eye coordinates (x right, y up, looking down -z):
    // (x_c, -y_c, -z_c) of the OpenCV camera frame; colours from SunSky.
    const Eigen::Matrix3d r_cn = pose.R_nav_from_camera.transpose();
    const Eigen::Vector3d o = pose.p_in_nav;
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
    const double near_m =
        std::max({kNearFraction * std::sqrt(nearest), kMinNearOfFar * far_m, 1e-4});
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
              const float irradiance =
                  static_cast<float>((lit ? sc.e_sun * cosine : 0.0) + sc.e_sky);
              for (int k = 0; k < 3; ++k) {
                const Eigen::Vector3d q =
                    r_cn * (Eigen::Map<const Eigen::Vector3d>(&sc.p[9 * i + 3 * k]) - o);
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
    const int tile = options_.max_tile_px;
    const int max_w = std::min(tile, context_->max_width());
    const int max_h = std::min(tile, context_->max_height());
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
            context_->Park();
            sc.tile.resize(4 * largest);
          }
          sc.tile_depth.resize(static_cast<size_t>(tw) * th);
          context_->MakeCurrent(sc.tile.data(), tw, th);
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
            for (const Scene::Batch& b : sc.batches) {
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
    if (sc.shadow.enabled && ShadowMask(view, pose)) {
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
  };

  // Samples of the view -> film, in sample order (as the ray tracer adds them).
  const auto resolve = [&](const View& view) {
    const float scale = kRadianceScale;
    const int codes = sc.tag_count + 1;
    const auto tag_of = [&](size_t px) {
      const int t = static_cast<int>(std::lround(sc.image[4 * px + 3] * codes)) - 1;
      return t >= 0 && t < sc.tag_count ? t : -1;
    };
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<int>(0, height, 8), [&](const tbb::blocked_range<int>& r) {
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
  };

  if (one_pose) {
    draw_view(sc.all, sample_poses[0]);
    resolve(sc.all);
  } else {
    for (int s = 0; s < spp; ++s) {
      draw_view(sc.single[s], sample_poses[s]);
      resolve(sc.single[s]);
    }
  }
  return film;
}

RenderedFrame OsmesaScenarioRenderer::Finish(std::vector<CameraPose> poses, const CameraPose& pose,
                                             int frame) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  RenderedFrame out;
  out.frame = frame;
  out.time_s = FrameTime(reference_.scenario(), frame);
  out.pose = pose;
  const auto t0 = std::chrono::steady_clock::now();
  out.film = RenderFilm(poses);
  const auto t1 = std::chrono::steady_clock::now();
  SensorOptions sensor = SensorOptionsFor(reference_.scenario().render);
  sensor.threads = threads_;
  out.image = Develop(out.film, sensor, static_cast<std::uint64_t>(frame));
  out.render_ms = Ms(t0, t1);
  out.develop_ms = Ms(t1, std::chrono::steady_clock::now());
  return out;
}

RenderedFrame OsmesaScenarioRenderer::Render(int frame) const {
  const scenes::Scenario& s = reference_.scenario();
  return Finish(SamplePoses(s, frame), TruthCameraPose(s, FrameTime(s, frame)), frame);
}

RenderedFrame OsmesaScenarioRenderer::RenderAt(const CameraPose& pose, int frame) const {
  return Finish({pose}, pose, frame);
}

nlohmann::json OsmesaScenarioRenderer::Sidecar(
    const RenderedFrame& frame,
    const std::vector<std::pair<std::string, std::string>>& files) const {
  nlohmann::json j = reference_.Sidecar(frame, files);
  j["renderer"] = "osmesa";
  return j;
}

}  // namespace geoloc::renderer
