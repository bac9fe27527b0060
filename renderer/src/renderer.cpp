#include "geoloc/renderer/renderer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geoloc::renderer {
namespace {

// Embree asks for flush-to-zero and denormals-are-zero in every thread that traces.
void SetFlushToZero() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

struct PoseF {
  float r[3][3];
  float o[3];
  explicit PoseF(const CameraPose& pose) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r[i][j] = static_cast<float>(pose.R_nav_from_camera(i, j));
      o[i] = static_cast<float>(pose.p_in_nav[i]);
    }
  }
  // R * (x, y, z)
  void Rotate(float x, float y, float z, float out[3]) const {
    for (int i = 0; i < 3; ++i) out[i] = r[i][0] * x + r[i][1] * y + r[i][2] * z;
  }
};

int ThreadCount(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

}  // namespace

std::string RenderOptions::Check() const {
  if (threads < 0) return "threads must be >= 0 (0 = all cores)";
  if (tile_px < 1 || tile_px > 1024) return "tile_px must be in [1, 1024]";
  return "";
}

Renderer::Renderer(const World& world, const Camera& camera, const Integrator& integrator,
                   RenderOptions options)
    : world_(world), camera_(camera), integrator_(integrator), options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("RenderOptions: " + bad);
  }
}

Film Renderer::Render(const std::vector<CameraPose>& sample_poses) const {
  const int spp = camera_.samples_per_pixel();
  if (sample_poses.size() != 1 && static_cast<int>(sample_poses.size()) != spp) {
    throw std::invalid_argument("Renderer::Render: give one pose, or one per sample (" +
                                std::to_string(spp) + ")");
  }
  std::vector<PoseF> poses;
  for (int s = 0; s < spp; ++s) poses.emplace_back(sample_poses[sample_poses.size() == 1 ? 0 : s]);
  const int width = camera_.window().width;
  const int height = camera_.window().height;
  Film film(width, height, spp, world_.grey());
  const int central = camera_.central_sample();
  const bool packets = options_.packets;

  const auto render_tile = [&](int tx0, int tx1, int ty0, int ty1) {
    SetFlushToZero();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[kPacketSize];
    ShadingPoint points[kPacketSize];
    Rgb radiance[kPacketSize];
    float ddx[kPacketSize][3], ddy[kPacketSize][3], dir[kPacketSize][3];
    Rgb sum[kPacketSize];
    for (int y = ty0; y < ty1; ++y) {
      for (int x0 = tx0; x0 < tx1; x0 += kPacketSize) {
        const int count = std::min(kPacketSize, tx1 - x0);
        // The pixel's samples in order s = 0 .. spp-1, summed here and added
        // to the film once.
        for (int i = 0; i < kPacketSize; ++i) sum[i] = Rgb();
        for (int s = 0; s < spp; ++s) {
          const PoseF& pose = poses[s];
          const CameraRay* row = camera_.Row(y, s);
          for (int i = 0; i < kPacketSize; ++i) {
            const bool on = i < count;
            valid[i] = on ? -1 : 0;
            const CameraRay& ray = row[on ? x0 + i : x0];
            pose.Rotate(ray.x, ray.y, 1.0f, dir[i]);
            pose.Rotate(ray.dx_du, ray.dy_du, 0.0f, ddx[i]);
            pose.Rotate(ray.dx_dv, ray.dy_dv, 0.0f, ddy[i]);
            rh.ray.org_x[i] = pose.o[0];
            rh.ray.org_y[i] = pose.o[1];
            rh.ray.org_z[i] = pose.o[2];
            rh.ray.dir_x[i] = dir[i][0];
            rh.ray.dir_y[i] = dir[i][1];
            rh.ray.dir_z[i] = dir[i][2];
            rh.ray.tnear[i] = 0.0f;
            rh.ray.tfar[i] = INFINITY;
            rh.ray.time[i] = 0.0f;
            rh.ray.mask[i] = 0xFFFFFFFFu;
            rh.ray.id[i] = static_cast<unsigned>(i);
            rh.ray.flags[i] = 0;
            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
          }
          if (packets) {
            rtcIntersect16(valid, world_.scene(), &context, &rh);
          } else {
            for (int i = 0; i < count; ++i) {
              RTCRayHitN* rhn = reinterpret_cast<RTCRayHitN*>(&rh);
              RTCRayHit one = rtcGetRayHitFromRayHitN(rhn, kPacketSize, i);
              rtcIntersect1(world_.scene(), &context, &one);
              rh.ray.tfar[i] = one.ray.tfar;
              rtcCopyHitToHitN(RTCRayHitN_HitN(rhn, kPacketSize), &one.hit, kPacketSize, i);
            }
          }
          for (int i = 0; i < count; ++i) {
            ShadingPoint& sp = points[i];
            sp.hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
            if (!sp.hit) continue;
            RayHit hit;
            hit.hit = true;
            hit.t = rh.ray.tfar[i];
            hit.geom_id = rh.hit.geomID[i];
            hit.prim_id = rh.hit.primID[i];
            hit.u = rh.hit.u[i];
            hit.v = rh.hit.v[i];
            const Eigen::Map<const Eigen::Vector3f> d(dir[i]);
            Eigen::Vector3f n(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
            n.normalize();
            float dn = d.dot(n);
            if (dn > 0.0f) {
              n = -n;
              dn = -dn;
            }
            sp.normal = n;
            sp.p_in_nav = Eigen::Map<const Eigen::Vector3f>(pose.o) + hit.t * d;
            // Ray differentials (Igehy): dP = t dD - (t dD.n / D.n) D.
            float dpdx[3], dpdy[3];
            const Eigen::Map<const Eigen::Vector3f> dx(ddx[i]), dy(ddy[i]);
            const float kx = dn != 0.0f ? hit.t * dx.dot(n) / dn : 0.0f;
            const float ky = dn != 0.0f ? hit.t * dy.dot(n) / dn : 0.0f;
            for (int c = 0; c < 3; ++c) {
              dpdx[c] = hit.t * ddx[i][c] - kx * dir[i][c];
              dpdy[c] = hit.t * ddy[i][c] - ky * dir[i][c];
            }
            sp.albedo = world_.Albedo(hit, dpdx, dpdy);
          }
          integrator_.Shade(world_, points, count, radiance);
          for (int i = 0; i < count; ++i) {
            sum[i] += radiance[i];
            if (s == central) {
              const bool hit = points[i].hit;
              film.SetCentral(x0 + i, y, hit ? rh.ray.tfar[i] : INFINITY,
                              hit ? world_.surface(rh.hit.geomID[i]).tag_index : -1);
            }
          }
        }
        for (int i = 0; i < count; ++i) film.Add(x0 + i, y, sum[i]);
      }
    }
  };

  const int tile = options_.tile_px;
  tbb::task_arena arena(ThreadCount(options_.threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, height, tile),
        [&](const tbb::blocked_range<int>& r) { render_tile(0, width, r.begin(), r.end()); },
        tbb::simple_partitioner());
  });
  return film;
}

long long Renderer::TraceOnly(const CameraPose& pose_in, bool packets) const {
  const PoseF pose(pose_in);
  const int spp = camera_.samples_per_pixel();
  const int width = camera_.window().width;
  const int height = camera_.window().height;
  const int tile = options_.tile_px;
  tbb::task_arena arena(ThreadCount(options_.threads));
  long long hits = 0;
  arena.execute([&] {
    hits = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, height, tile), 0LL,
        [&](const tbb::blocked_range<int>& rows, long long acc) {
          SetFlushToZero();
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          alignas(64) RTCRayHit16 rh;
          alignas(64) int valid[kPacketSize];
          for (int s = 0; s < spp; ++s) {
            for (int y = rows.begin(); y < rows.end(); ++y) {
              for (int x = 0; x < width; x += packets ? kPacketSize : 1) {
                if (!packets) {
                  const CameraRay& ray = camera_.Ray(x, y, s);
                  RTCRayHit one;
                  float d[3];
                  pose.Rotate(ray.x, ray.y, 1.0f, d);
                  one.ray.org_x = pose.o[0];
                  one.ray.org_y = pose.o[1];
                  one.ray.org_z = pose.o[2];
                  one.ray.dir_x = d[0];
                  one.ray.dir_y = d[1];
                  one.ray.dir_z = d[2];
                  one.ray.tnear = 0.0f;
                  one.ray.tfar = INFINITY;
                  one.ray.time = 0.0f;
                  one.ray.mask = 0xFFFFFFFFu;
                  one.ray.id = 0;
                  one.ray.flags = 0;
                  one.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                  one.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                  rtcIntersect1(world_.scene(), &context, &one);
                  acc += one.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                  continue;
                }
                const int count = std::min(kPacketSize, width - x);
                const CameraRay* row = camera_.Row(y, s);
                for (int i = 0; i < kPacketSize; ++i) {
                  valid[i] = i < count ? -1 : 0;
                  const CameraRay& ray = row[i < count ? x + i : x];
                  float d[3];
                  pose.Rotate(ray.x, ray.y, 1.0f, d);
                  rh.ray.org_x[i] = pose.o[0];
                  rh.ray.org_y[i] = pose.o[1];
                  rh.ray.org_z[i] = pose.o[2];
                  rh.ray.dir_x[i] = d[0];
                  rh.ray.dir_y[i] = d[1];
                  rh.ray.dir_z[i] = d[2];
                  rh.ray.tnear[i] = 0.0f;
                  rh.ray.tfar[i] = INFINITY;
                  rh.ray.time[i] = 0.0f;
                  rh.ray.mask[i] = 0xFFFFFFFFu;
                  rh.ray.id[i] = static_cast<unsigned>(i);
                  rh.ray.flags[i] = 0;
                  rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
                  rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
                }
                rtcIntersect16(valid, world_.scene(), &context, &rh);
                for (int i = 0; i < count; ++i) acc += rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
              }
            }
          }
          return acc;
        },
        [](long long a, long long b) { return a + b; }, tbb::simple_partitioner());
  });
  return hits;
}

}  // namespace geoloc::renderer
