#include "geoloc/renderer/embree_tracer.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "embree_packet_kernels.h"

namespace geoloc::renderer {
namespace {

int ThreadCount(int requested) {
  return requested > 0 ? requested : tbb::this_task_arena::max_concurrency();
}

}  // namespace

std::string EmbreeTracerOptions::Check() const {
  if (threads < 0) return "threads must be >= 0 (0 = all cores)";
  if (tile_px < 1 || tile_px > 1024) return "tile_px must be in [1, 1024]";
  return "";
}

EmbreeTracer::EmbreeTracer(const EmbreeScene& scene, const Camera& camera,
                           const Integrator& integrator, EmbreeTracerOptions options)
    : scene_(scene), camera_(camera), integrator_(integrator), options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("EmbreeTracerOptions: " + bad);
  }
}

Film EmbreeTracer::Render(const std::vector<geometry::Rigid3d>& sample_poses) const {
  return std::move(Render(sample_poses, {camera_.window()}).front());
}

std::vector<Film> EmbreeTracer::Render(const std::vector<geometry::Rigid3d>& sample_poses,
                                       const std::vector<PixelWindow>& windows,
                                       const std::vector<RTCSceneTy*>& moving_tags) const {
  const int spp = camera_.samples_per_pixel();
  if (sample_poses.size() != 1 && static_cast<int>(sample_poses.size()) != spp) {
    throw std::invalid_argument("EmbreeTracer::Render: give one pose, or one per sample (" +
                                std::to_string(spp) + ")");
  }
  if (moving_tags.size() > 1 && static_cast<int>(moving_tags.size()) != spp) {
    throw std::invalid_argument(
        "EmbreeTracer::Render: give no moving-tag scene, one, or one per sample (" +
        std::to_string(spp) + ")");
  }

  const PixelWindow& area = camera_.window();
  std::vector<Film> films;
  for (const PixelWindow& w : windows) {
    if (w.width <= 0 || w.height <= 0 || w.x0 < area.x0 || w.y0 < area.y0 ||
        w.x0 + w.width > area.x0 + area.width || w.y0 + w.height > area.y0 + area.height) {
      throw std::invalid_argument("EmbreeTracer::Render: a window lies outside the camera's");
    }
    films.emplace_back(w.width, w.height, spp, scene_.grey());
  }
  if (windows.empty()) return films;
  if (scene_.mesh().any_moving_tag() && moving_tags.empty()) {
    throw std::invalid_argument(
        "EmbreeTracer::Render: the world has moving tags: give their scene (EmbreeMovingTags)");
  }
  std::vector<NavFromCameraF> poses;
  for (int s = 0; s < spp; ++s) poses.emplace_back(sample_poses[sample_poses.size() == 1 ? 0 : s]);
  const int central = camera_.central_sample();
  const bool packets = options_.packets;
  const bool grey = scene_.grey();
  const bool simd = options_.simd;
  const TextureKernel kernel = simd ? TextureKernel::kAuto : TextureKernel::kPortable;

  // Columns tx0 .. tx1 - 1 of rows ty0 .. ty1 - 1 of the camera's table into
  // `film`, whose pixel (0, 0) is table pixel (ox, oy).
  const auto render_tile = [&](Film& film, int ox, int oy, int tx0, int tx1, int ty0, int ty1) {
    const ScopedFlushToZero flush_to_zero;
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
          const NavFromCameraF& pose = poses[s];
          // The moving tags' scene of this sample's time, traced second:
          // Embree keeps the static hit unless a tag is nearer (tfar).
          RTCSceneTy* const moving =
              moving_tags.empty() ? nullptr : moving_tags[moving_tags.size() == 1 ? 0 : s];
          FillPrimaryRays<true>(pose, camera_.Row(y, s), x0, count, simd, rh, valid, rays);
          if (packets) {
            rtcIntersect16(valid, scene_.scene(), &context, &rh);
            if (moving) rtcIntersect16(valid, moving, &context, &rh);
          } else {
            for (int i = 0; i < count; ++i) {
              RTCRayHitN* rhn = reinterpret_cast<RTCRayHitN*>(&rh);
              RTCRayHit one = rtcGetRayHitFromRayHitN(rhn, kPacketSize, i);
              rtcIntersect1(scene_.scene(), &context, &one);
              if (moving) rtcIntersect1(moving, &context, &one);
              rh.ray.tfar[i] = one.ray.tfar;
              rtcCopyHitToHitN(RTCRayHitN_HitN(rhn, kPacketSize), &one.hit, kPacketSize, i);
            }
          }
          if (grey) {  // structure of arrays throughout, textures a packet at a time
            const unsigned hit_lanes = PacketHits(pose, rh, rays, count, simd, hits, shading);
            if (hit_lanes != 0) scene_.GreyAlbedo(hits, hit_lanes, shading.albedo, kernel);
            integrator_.ShadeGrey(scene_, shading, hit_lanes, count, grey_radiance);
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
              sp.p_in_nav = Eigen::Map<const Eigen::Vector3f>(pose.p_in_nav) + hit.t * d;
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
              sp.albedo = scene_.Albedo(hit, dpdx, dpdy);
            }
            integrator_.Shade(scene_, points, count, radiance);
            for (int i = 0; i < count; ++i) sum[i] += radiance[i];
          }
          if (s == central) {
            for (int i = 0; i < count; ++i) {
              const bool hit = rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
              film.SetCentral(x0 + i - ox, y - oy, hit ? rh.ray.tfar[i] : INFINITY,
                              hit ? scene_.surface(rh.hit.geomID[i]).tag_index : -1);
            }
          }
        }
        for (int i = 0; i < count; ++i) film.Add(x0 + i - ox, y - oy, sum[i]);
      }
    }
  };

  // Tasks: bands of tile_px rows of each window.
  struct Band {
    int window, y0, y1;  // rows of the window's film
  };
  std::vector<Band> bands;
  const int tile = options_.tile_px;
  for (size_t i = 0; i < windows.size(); ++i) {
    for (int y = 0; y < windows[i].height; y += tile) {
      bands.push_back({static_cast<int>(i), y, std::min(windows[i].height, y + tile)});
    }
  }
  tbb::task_arena arena(ThreadCount(options_.threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, bands.size(), 1),
        [&](const tbb::blocked_range<size_t>& r) {
          for (size_t b = r.begin(); b < r.end(); ++b) {
            const PixelWindow& w = windows[bands[b].window];
            const int ox = w.x0 - area.x0, oy = w.y0 - area.y0;
            render_tile(films[bands[b].window], ox, oy, ox, ox + w.width, oy + bands[b].y0,
                        oy + bands[b].y1);
          }
        },
        tbb::simple_partitioner());
  });
  return films;
}

long long EmbreeTracer::TraceOnly(const geometry::Rigid3d& pose_in, bool packets) const {
  const NavFromCameraF pose(pose_in);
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
          const ScopedFlushToZero flush_to_zero;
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
                  one.ray.org_x = pose.p_in_nav[0];
                  one.ray.org_y = pose.p_in_nav[1];
                  one.ray.org_z = pose.p_in_nav[2];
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
                  rtcIntersect1(scene_.scene(), &context, &one);
                  acc += one.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                  continue;
                }
                const int count = std::min(kPacketSize, width - x);
                FillPrimaryRays<false>(pose, camera_.Row(y, s), x, count, options_.simd, rh, valid,
                                       rays);
                rtcIntersect16(valid, scene_.scene(), &context, &rh);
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

Film EmbreeTracer::TraceAndTap(const std::vector<geometry::Rigid3d>& sample_poses) const {
  if (!scene_.grey()) throw std::logic_error("EmbreeTracer::TraceAndTap: the world is not grey");
  const int spp = camera_.samples_per_pixel();
  if (sample_poses.size() != 1 && static_cast<int>(sample_poses.size()) != spp) {
    throw std::invalid_argument("EmbreeTracer::TraceAndTap: give one pose, or one per sample");
  }
  std::vector<NavFromCameraF> poses;
  for (int s = 0; s < spp; ++s) poses.emplace_back(sample_poses[sample_poses.size() == 1 ? 0 : s]);
  const int width = camera_.window().width;
  const int height = camera_.window().height;
  const int tile = options_.tile_px;
  const bool simd = options_.simd;
  const TextureKernel kernel = simd ? TextureKernel::kAuto : TextureKernel::kPortable;
  const SceneMesh& mesh = scene_.mesh();
  Film film(width, height, spp, true);
  tbb::task_arena arena(ThreadCount(options_.threads));
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, height, tile),
        [&](const tbb::blocked_range<int>& rows) {
          const ScopedFlushToZero flush_to_zero;
          RTCIntersectContext context;
          rtcInitIntersectContext(&context);
          context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          alignas(64) RTCRayHit16 rh;
          alignas(64) int valid[kPacketSize];
          alignas(64) float u[kPacketSize], v[kPacketSize], tap[kPacketSize];
          float albedo[kPacketSize], sum[kPacketSize];
          PacketRays rays;
          for (int y = rows.begin(); y < rows.end(); ++y) {
            for (int x = 0; x < width; x += kPacketSize) {
              const int count = std::min(kPacketSize, width - x);
              for (int i = 0; i < kPacketSize; ++i) sum[i] = 0.0f;
              for (int s = 0; s < spp; ++s) {
                FillPrimaryRays<false>(poses[s], camera_.Row(y, s), x, count, simd, rh, valid,
                                       rays);
                rtcIntersect16(valid, scene_.scene(), &context, &rh);
                unsigned lanes = 0;
                for (int i = 0; i < count; ++i) {
                  albedo[i] = 0.0f;  // sky
                  lanes |= static_cast<unsigned>(rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) << i;
                }
                while (lanes != 0) {  // the lanes of one surface at a time, as GreyAlbedo
                  const unsigned geom = rh.hit.geomID[__builtin_ctz(lanes)];
                  const Surface& surface = mesh.surfaces[geom];
                  unsigned same = 0;
                  for (int i = 0; i < count; ++i) {
                    if ((lanes >> i & 1u) && rh.hit.geomID[i] == geom) same |= 1u << i;
                  }
                  lanes &= ~same;
                  if (!surface.texture) {
                    for (int i = 0; i < count; ++i) {
                      if (same >> i & 1u) albedo[i] = surface.factor.r;
                    }
                    continue;
                  }
                  const int first = __builtin_ctz(same);
                  for (int i = 0; i < kPacketSize; ++i) {
                    const int l = (same >> i & 1u) ? i : first;  // unused lanes repeat one
                    const SurfaceTriangle& tri = surface.triangles[rh.hit.primID[l]];
                    u[i] = tri.uv0[0] + rh.hit.u[l] * tri.duv1[0] + rh.hit.v[l] * tri.duv2[0];
                    v[i] = tri.uv0[1] + rh.hit.u[l] * tri.duv1[1] + rh.hit.v[l] * tri.duv2[1];
                  }
                  surface.texture->BilinearGrey(u, v, tap, kernel);
                  for (int i = 0; i < count; ++i) {
                    if (same >> i & 1u) albedo[i] = tap[i] * surface.factor.r;
                  }
                }
                for (int i = 0; i < count; ++i) sum[i] += albedo[i];
              }
              for (int i = 0; i < count; ++i) film.Add(x + i, y, Rgb(sum[i]));
            }
          }
        },
        tbb::simple_partitioner());
  });
  return film;
}

}  // namespace geoloc::renderer
