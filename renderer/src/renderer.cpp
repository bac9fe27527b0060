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
#include <cstring>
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

// Directions (and, with kDifferentials, their pixel derivatives) of the
// packet's primary rays in nav, structure of arrays.
struct PacketRays {
  alignas(64) float dir[3][kPacketSize];
  alignas(64) float ddx[3][kPacketSize];
  alignas(64) float ddy[3][kPacketSize];
};

// The primary rays of pixels x0 .. x0 + count - 1 of a camera row, into the
// Embree packet: shared by the renderer and the bare loop, so that both
// trace the same rays. Lanes past `count` repeat pixel x0 and are invalid.
template <bool kDifferentials>
void FillPrimaryRays(const PoseF& pose, const CameraRay* row, int x0, int count, RTCRayHit16& rh,
                     int* valid, PacketRays& rays) {
  for (int i = 0; i < kPacketSize; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    const CameraRay& ray = row[on ? x0 + i : x0];
    float d[3];
    pose.Rotate(ray.x, ray.y, 1.0f, d);
    for (int c = 0; c < 3; ++c) rays.dir[c][i] = d[c];
    if (kDifferentials) {
      float dx[3], dy[3];
      pose.Rotate(ray.dx_du, ray.dy_du, 0.0f, dx);
      pose.Rotate(ray.dx_dv, ray.dy_dv, 0.0f, dy);
      for (int c = 0; c < 3; ++c) {
        rays.ddx[c][i] = dx[c];
        rays.ddy[c][i] = dy[c];
      }
    }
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
}

// Grey fast path, after intersection: the hits of the packet as texture
// lanes and shading lanes. Returns the mask of lanes that met a surface.
// Ray differentials (Igehy): dP = t dD - (t dD.n / D.n) D, on the plane of
// the hit.
__attribute__((target_clones("avx2", "default"))) unsigned PacketHits(const PoseF& pose,
                                                                      const RTCRayHit16& rh,
                                                                      const PacketRays& rays,
                                                                      int count, HitLanes& hits,
                                                                      ShadingLanes& shading) {
  unsigned mask = 0;
  for (int i = 0; i < count; ++i) {
    if (rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) mask |= 1u << i;
  }
  // Local copies, unconditional loads and selects only, so that the loop
  // vectorises (GCC does not vectorise reads of Embree's packet structs).
  alignas(64) float tfar[kPacketSize], ng[3][kPacketSize];
  alignas(64) unsigned geom[kPacketSize];
  std::memcpy(tfar, rh.ray.tfar, sizeof tfar);
  std::memcpy(ng[0], rh.hit.Ng_x, sizeof ng[0]);
  std::memcpy(ng[1], rh.hit.Ng_y, sizeof ng[1]);
  std::memcpy(ng[2], rh.hit.Ng_z, sizeof ng[2]);
  std::memcpy(geom, rh.hit.geomID, sizeof geom);
  std::memcpy(hits.geom_id, rh.hit.geomID, sizeof hits.geom_id);
  std::memcpy(hits.prim_id, rh.hit.primID, sizeof hits.prim_id);
  std::memcpy(hits.u, rh.hit.u, sizeof hits.u);
  std::memcpy(hits.v, rh.hit.v, sizeof hits.v);
  for (int i = 0; i < kPacketSize; ++i) {
    const bool on = (geom[i] != RTC_INVALID_GEOMETRY_ID) & (i < count);
    const float t = on ? tfar[i] : 0.0f;
    float n[3] = {ng[0][i], ng[1][i], ng[2][i]};
    const float len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    const float inv_len = 1.0f / std::sqrt(on & (len2 > 0.0f) ? len2 : 1.0f);
    float dn = 0.0f, nx = 0.0f, ny = 0.0f;
    for (int c = 0; c < 3; ++c) n[c] *= inv_len;
    for (int c = 0; c < 3; ++c) dn += rays.dir[c][i] * n[c];
    const float sign = dn > 0.0f ? -1.0f : 1.0f;  // face the incoming ray
    dn *= sign;
    for (int c = 0; c < 3; ++c) {
      n[c] *= sign;
      nx += rays.ddx[c][i] * n[c];
      ny += rays.ddy[c][i] * n[c];
    }
    const bool oblique = dn != 0.0f;
    const float inv_dn = 1.0f / (oblique ? dn : 1.0f);
    const float kx = oblique ? t * nx * inv_dn : 0.0f;
    const float ky = oblique ? t * ny * inv_dn : 0.0f;
    for (int c = 0; c < 3; ++c) {
      shading.normal[c][i] = n[c];
      shading.p_in_nav[c][i] = pose.o[c] + t * rays.dir[c][i];
      hits.dpdx[c][i] = t * rays.ddx[c][i] - kx * rays.dir[c][i];
      hits.dpdy[c][i] = t * rays.ddy[c][i] - ky * rays.dir[c][i];
    }
  }
  return mask;
}

static_assert(kPacketSize == kTextureLanes, "a packet of hits is a packet of texture lanes");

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
  const bool grey = world_.grey();

  const auto render_tile = [&](int tx0, int tx1, int ty0, int ty1) {
    SetFlushToZero();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[kPacketSize];
    PacketRays rays;
    HitLanes hits;
    ShadingLanes shading;
    ShadingPoint points[kPacketSize];
    Rgb radiance[kPacketSize];
    alignas(64) float grey_radiance[kPacketSize];
    Rgb sum[kPacketSize];
    for (int y = ty0; y < ty1; ++y) {
      for (int x0 = tx0; x0 < tx1; x0 += kPacketSize) {
        const int count = std::min(kPacketSize, tx1 - x0);
        // The pixel's samples in order s = 0 .. spp-1, summed here and added
        // to the film once.
        for (int i = 0; i < kPacketSize; ++i) sum[i] = Rgb();
        for (int s = 0; s < spp; ++s) {
          const PoseF& pose = poses[s];
          FillPrimaryRays<true>(pose, camera_.Row(y, s), x0, count, rh, valid, rays);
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
          if (grey) {  // structure of arrays throughout, textures a packet at a time
            const unsigned hit_lanes = PacketHits(pose, rh, rays, count, hits, shading);
            if (hit_lanes != 0) world_.GreyAlbedo(hits, hit_lanes, shading.albedo);
            integrator_.ShadeGrey(world_, shading, hit_lanes, count, grey_radiance);
            for (int i = 0; i < count; ++i) sum[i].r += grey_radiance[i];
          } else {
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
              const Eigen::Vector3f d(rays.dir[0][i], rays.dir[1][i], rays.dir[2][i]);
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
              const Eigen::Vector3f dx(rays.ddx[0][i], rays.ddx[1][i], rays.ddx[2][i]);
              const Eigen::Vector3f dy(rays.ddy[0][i], rays.ddy[1][i], rays.ddy[2][i]);
              const float kx = dn != 0.0f ? hit.t * dx.dot(n) / dn : 0.0f;
              const float ky = dn != 0.0f ? hit.t * dy.dot(n) / dn : 0.0f;
              for (int c = 0; c < 3; ++c) {
                dpdx[c] = hit.t * dx[c] - kx * d[c];
                dpdy[c] = hit.t * dy[c] - ky * d[c];
              }
              sp.albedo = world_.Albedo(hit, dpdx, dpdy);
            }
            integrator_.Shade(world_, points, count, radiance);
            for (int i = 0; i < count; ++i) sum[i] += radiance[i];
          }
          if (s == central) {
            for (int i = 0; i < count; ++i) {
              const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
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
          PacketRays rays;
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
                FillPrimaryRays<false>(pose, camera_.Row(y, s), x, count, rh, valid, rays);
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
