#include "geoloc/renderer/integrator.h"

#include <embree3/rtcore.h>
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cpu_features.h"

namespace geoloc::renderer {
namespace {
constexpr float kBoundsPadM = 0.01f;  // the shadow casters' bounds, widened by this, metres
// Bounds of the shadow-ray origins p + offset n over the lanes in `lanes`
// (min and max are exact, so both kernels give the same bits).
void OriginBoundsPortable(const float (*p)[kPacketSize], const float (*n)[kPacketSize],
                          float offset, unsigned lanes, float* lo, float* hi) {
  for (int c = 0; c < 3; ++c) {
    lo[c] = INFINITY;
    hi[c] = -INFINITY;
  }
  for (int i = 0; i < kPacketSize; ++i) {
    if (!(lanes >> i & 1u)) continue;
    for (int c = 0; c < 3; ++c) {
      const float o = p[c][i] + offset * n[c][i];
      lo[c] = std::min(lo[c], o);
      hi[c] = std::max(hi[c], o);
    }
  }
}

__attribute__((target("avx2"))) void OriginBoundsAvx2(const float (*p)[kPacketSize],
                                                      const float (*n)[kPacketSize], float offset,
                                                      unsigned lanes, float* lo, float* hi) {
  const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256 inf = _mm256_set1_ps(INFINITY);
  const __m256 minus_inf = _mm256_set1_ps(-INFINITY);
  const __m256 off = _mm256_set1_ps(offset);
  __m256 use[2];
  for (int h = 0; h < 2; ++h) {
    const __m256i m = _mm256_set1_epi32(static_cast<int>(lanes >> (8 * h)));
    use[h] = _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(m, bit), bit));
  }
  for (int c = 0; c < 3; ++c) {
    __m256 vlo = inf, vhi = minus_inf;
    for (int h = 0; h < 2; ++h) {
      const __m256 o = _mm256_add_ps(_mm256_loadu_ps(p[c] + 8 * h),
                                     _mm256_mul_ps(off, _mm256_loadu_ps(n[c] + 8 * h)));
      vlo = _mm256_min_ps(vlo, _mm256_blendv_ps(inf, o, use[h]));
      vhi = _mm256_max_ps(vhi, _mm256_blendv_ps(minus_inf, o, use[h]));
    }
    alignas(32) float a[8], b[8];
    _mm256_store_ps(a, vlo);
    _mm256_store_ps(b, vhi);
    lo[c] = a[0];
    hi[c] = b[0];
    for (int k = 1; k < 8; ++k) {
      lo[c] = std::min(lo[c], a[k]);
      hi[c] = std::max(hi[c], b[k]);
    }
  }
}

void OriginBounds(const float (*p)[kPacketSize], const float (*n)[kPacketSize], float offset,
                  unsigned lanes, float* lo, float* hi) {
  if (CpuHasAvx2()) {
    OriginBoundsAvx2(p, n, offset, lanes, lo, hi);
  } else {
    OriginBoundsPortable(p, n, offset, lanes, lo, hi);
  }
}

}  // namespace

SunSkyIntegrator::SunSkyIntegrator(const SunSkyOptions& options) : options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("SunSkyOptions: " + bad);
  }
  sun_ = SunInNav(options_);
  for (int c = 0; c < 3; ++c) sun_inv_[c] = sun_[c] != 0.0f ? 1.0f / sun_[c] : 0.0f;
}

void Integrator::ShadeGrey(const EmbreeScene& world, const ShadingLanes& lanes, unsigned hits,
                           int count, float* radiance) const {
  ShadingPoint points[kPacketSize];
  Rgb rgb[kPacketSize];
  for (int i = 0; i < count; ++i) {
    ShadingPoint& sp = points[i];
    sp.hit = (hits >> i & 1u) != 0;
    if (!sp.hit) continue;
    for (int c = 0; c < 3; ++c) {
      sp.p_in_nav[c] = lanes.p_in_nav[c][i];
      sp.normal[c] = lanes.normal[c][i];
    }
    sp.albedo = Rgb(lanes.albedo[i]);
  }
  Shade(world, points, count, rgb);
  for (int i = 0; i < count; ++i) radiance[i] = rgb[i].r;
}

unsigned SunSkyIntegrator::SunVisible(const EmbreeScene& world, const float (*p)[kPacketSize],
                                      const float (*n)[kPacketSize], unsigned facing) const {
  // Shadow rays go only to what can cast a shadow (EmbreeScene::shadow_scene, which
  // leaves out the flat ground and its tags: exact when the rays start more
  // than kTagLiftM off the surface), and only where the ray towards the sun
  // passes through that scene's bounds.
  const bool cull = options_.shadow_offset_m > kTagLiftM;
  RTCSceneTy* const scene = cull ? world.shadow_scene() : world.scene();
  if (!options_.shadows || !scene || facing == 0) return facing;
  alignas(64) int valid[kPacketSize];
  alignas(64) RTCRay16 rays;
  const float offset = static_cast<float>(options_.shadow_offset_m);
  const Eigen::Vector3f& lo = world.shadow_lower();
  const Eigen::Vector3f& hi = world.shadow_upper();
  if (cull) {
    // The whole packet first: the shadow rays from a box P of origins can
    // meet the casters' box B only if the ray t sun, t >= 0, meets the
    // Minkowski difference B - P. Most packets are far from every caster.
    float p_lo[3], p_hi[3];
    OriginBounds(p, n, offset, facing, p_lo, p_hi);
    float t0 = 0.0f, t1 = INFINITY;
    bool meets = true;
    for (int c = 0; c < 3 && meets; ++c) {
      const float lo_c = lo[c] - kBoundsPadM - p_hi[c];
      const float hi_c = hi[c] + kBoundsPadM - p_lo[c];
      if (sun_[c] == 0.0f) {
        meets = lo_c <= 0.0f && hi_c >= 0.0f;
        continue;
      }
      float a = lo_c * sun_inv_[c];
      float b = hi_c * sun_inv_[c];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      meets = t0 <= t1;
    }
    if (!meets) return facing;
  }
  unsigned traced = 0;
  for (int i = 0; i < kPacketSize; ++i) {
    const bool on = (facing >> i & 1u) != 0;
    float o[3];
    for (int c = 0; c < 3; ++c) o[c] = on ? p[c][i] + offset * n[c][i] : 0.0f;
    bool need = on;
    if (need && cull) {  // slab test of o + t sun, t >= 0, against the bounds
      float t0 = 0.0f, t1 = INFINITY;
      for (int c = 0; c < 3 && need; ++c) {
        if (sun_[c] == 0.0f) {
          need = o[c] >= lo[c] - kBoundsPadM && o[c] <= hi[c] + kBoundsPadM;
          continue;
        }
        const float inv = sun_inv_[c];
        float a = (lo[c] - kBoundsPadM - o[c]) * inv;
        float b = (hi[c] + kBoundsPadM - o[c]) * inv;
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        need = t0 <= t1;
      }
    }
    valid[i] = need ? -1 : 0;
    if (need) traced |= 1u << i;
    rays.org_x[i] = o[0];
    rays.org_y[i] = o[1];
    rays.org_z[i] = o[2];
    rays.dir_x[i] = sun_.x();
    rays.dir_y[i] = sun_.y();
    rays.dir_z[i] = sun_.z();
    rays.tnear[i] = 0.0f;
    rays.tfar[i] = INFINITY;
    rays.time[i] = 0.0f;
    rays.mask[i] = 0xFFFFFFFFu;
    rays.id[i] = static_cast<unsigned>(i);
    rays.flags[i] = 0;
  }
  if (traced == 0) return facing;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded16(valid, scene, &context, &rays);
  unsigned visible = facing;
  for (int i = 0; i < kPacketSize; ++i) {
    if ((traced >> i & 1u) && rays.tfar[i] < 0.0f) visible &= ~(1u << i);
  }
  return visible;
}

void SunSkyIntegrator::Shade(const EmbreeScene& world, const ShadingPoint* points, int count,
                             Rgb* radiance) const {
  const float e_sun = static_cast<float>(options_.sun_irradiance);
  const float e_sky = static_cast<float>(options_.sky_ambient);
  alignas(64) float p[3][kPacketSize] = {}, n[3][kPacketSize] = {};
  float cosine[kPacketSize];
  unsigned facing = 0;
  for (int i = 0; i < count; ++i) {
    cosine[i] = points[i].hit ? points[i].normal.dot(sun_) : 0.0f;
    if (cosine[i] > 0.0f && e_sun > 0.0f) facing |= 1u << i;
    for (int c = 0; c < 3; ++c) {
      p[c][i] = points[i].p_in_nav[c];
      n[c][i] = points[i].normal[c];
    }
  }
  const unsigned lit = SunVisible(world, p, n, facing);
  const Rgb sky(static_cast<float>(options_.sky_radiance));
  for (int i = 0; i < count; ++i) {
    if (!points[i].hit) {
      radiance[i] = sky;
      continue;
    }
    const float irradiance = ((lit >> i & 1u) ? e_sun * cosine[i] : 0.0f) + e_sky;
    radiance[i] = points[i].albedo * irradiance;
  }
}

void SunSkyIntegrator::ShadeGrey(const EmbreeScene& world, const ShadingLanes& lanes, unsigned hits,
                                 int count, float* radiance) const {
  const float e_sun = static_cast<float>(options_.sun_irradiance);
  const float e_sky = static_cast<float>(options_.sky_ambient);
  const float sky = static_cast<float>(options_.sky_radiance);
  alignas(64) float cosine[kPacketSize];
  unsigned facing = 0;
  for (int i = 0; i < kPacketSize; ++i) {
    cosine[i] =
        lanes.normal[0][i] * sun_[0] + lanes.normal[1][i] * sun_[1] + lanes.normal[2][i] * sun_[2];
  }
  for (int i = 0; i < count; ++i) {
    if ((hits >> i & 1u) && cosine[i] > 0.0f && e_sun > 0.0f) facing |= 1u << i;
  }
  const unsigned lit = SunVisible(world, lanes.p_in_nav, lanes.normal, facing);
  for (int i = 0; i < count; ++i) {
    const float irradiance = ((lit >> i & 1u) ? e_sun * cosine[i] : 0.0f) + e_sky;
    radiance[i] = (hits >> i & 1u) ? lanes.albedo[i] * irradiance : sky;
  }
}

}  // namespace geoloc::renderer
