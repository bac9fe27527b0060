#include "osmesa_scene.h"

#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

namespace geoloc::renderer {
namespace {

// Triangle f of a surface with float vertices `vb`: its corners in double.
void TriangleVertices(const float* vb, const std::uint32_t* ib, size_t f, Eigen::Vector3d v[3]) {
  for (int k = 0; k < 3; ++k) {
    const float* q = vb + 3 * static_cast<size_t>(ib[3 * f + k]);
    v[k] = Eigen::Vector3d(q[0], q[1], q[2]);
  }
}

void SetBox(const Eigen::Vector3d v[3], double* box) {
  const Eigen::Vector3d lo = v[0].cwiseMin(v[1]).cwiseMin(v[2]);
  const Eigen::Vector3d hi = v[0].cwiseMax(v[1]).cwiseMax(v[2]);
  for (int c = 0; c < 3; ++c) {
    box[c] = lo[c];
    box[3 + c] = hi[c];
  }
}

}  // namespace

void PlaceMovingTags(const SceneMesh& mesh, double t_s, OsmesaScene& sc) {
  for (const OsmesaScene::Batch& batch : sc.batches) {
    if (!batch.moves) continue;
    const Surface& s = mesh.surfaces[batch.surface];
    const std::vector<float> positions = mesh.SurfacePositionsAt(batch.surface, t_s);
    for (size_t f = 0; f < batch.count; ++f) {
      const size_t i = batch.first + f;
      Eigen::Vector3d v[3];
      TriangleVertices(positions.data(), s.indices.data(), f, v);
      for (int k = 0; k < 3; ++k) {
        for (int c = 0; c < 3; ++c) sc.p[9 * i + 3 * k + c] = v[k][c];
      }
      SetBox(v, &sc.box[6 * i]);
    }
  }
}

void UploadScene(const SceneMesh& mesh, const SunSkyOptions& light, float max_anisotropy,
                 OsmesaContext& context, OsmesaScene& sc) {
  sc.sun = SunInNav(light).cast<double>();
  sc.e_sun = light.sun_irradiance;
  sc.e_sky = light.sky_ambient;
  sc.sky = light.sky_radiance;
  sc.tag_count = static_cast<int>(mesh.tags.size());
  sc.anisotropy = std::min(max_anisotropy, context.max_anisotropy());

  // Geometry: the mesh's triangles, tags last.
  context.Park();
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

  for (const bool tags : {false, true}) {
    for (size_t surface = 0; surface < mesh.surfaces.size(); ++surface) {
      const Surface& s = mesh.surfaces[surface];
      if ((s.tag_index >= 0) != tags || s.triangles.empty()) continue;
      const float* vb = s.positions.data();
      const std::uint32_t* ib = s.indices.data();
      OsmesaScene::Batch batch;
      batch.tag = tags;
      batch.clamp = tags;  // tag prints clamp; ground and glTF textures repeat (scene_mesh.cpp)
      batch.texture = s.texture ? upload(*s.texture, batch.clamp) : 0;
      batch.first = sc.normal.size() / 3;
      batch.count = s.triangles.size();
      batch.surface = surface;
      batch.moves = std::find(mesh.moving_surfaces.begin(), mesh.moving_surfaces.end(), surface) !=
                    mesh.moving_surfaces.end();
      for (size_t f = 0; f < s.triangles.size(); ++f) {
        Eigen::Vector3d v[3];
        TriangleVertices(vb, ib, f, v);
        for (int k = 0; k < 3; ++k) {
          for (int c = 0; c < 3; ++c) sc.p.push_back(v[k][c]);
        }
        Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
        n = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
        for (int c = 0; c < 3; ++c) sc.normal.push_back(n[c]);
        sc.box.resize(sc.box.size() + 6);
        SetBox(v, &sc.box[sc.box.size() - 6]);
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
}

OsmesaView MakeView(const TabulatedCamera& cam, const scenes::CameraIntrinsics& k,
                    double distortion_oversample, const std::vector<int>& samples, int strata) {
  const PixelWindow& win = cam.window();
  const bool distorted = !k.distortion.IsZero();
  OsmesaView v;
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
  double scale = distortion_oversample * strata;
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
}

}  // namespace geoloc::renderer
