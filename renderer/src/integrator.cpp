#include "geoloc/renderer/integrator.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geoloc::renderer {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr float kBoundsPadM = 0.01f;  // the shadow casters' bounds, widened by this, metres
}  // namespace

std::string SunSkyOptions::Check() const {
  if (!std::isfinite(sun_azimuth_deg)) return "sun_azimuth_deg must be finite";
  if (!(sun_elevation_deg > 0.0 && sun_elevation_deg <= 90.0)) {
    return "sun_elevation_deg must be in (0, 90]";
  }
  if (!(sun_irradiance >= 0.0) || !std::isfinite(sun_irradiance)) {
    return "sun_irradiance must be >= 0";
  }
  if (!(sky_ambient >= 0.0) || !std::isfinite(sky_ambient)) return "sky_ambient must be >= 0";
  if (!(sky_radiance >= 0.0) || !std::isfinite(sky_radiance)) return "sky_radiance must be >= 0";
  if (!(shadow_offset_m > 0.0) || !std::isfinite(shadow_offset_m)) {
    return "shadow_offset_m must be > 0";
  }
  return "";
}

SunSkyIntegrator::SunSkyIntegrator(const SunSkyOptions& options) : options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("SunSkyOptions: " + bad);
  }
  const double az = options_.sun_azimuth_deg * kPi / 180.0;
  const double el = options_.sun_elevation_deg * kPi / 180.0;
  sun_ = Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)),
                         static_cast<float>(std::cos(el) * std::sin(az)),
                         static_cast<float>(-std::sin(el)));
  for (int c = 0; c < 3; ++c) sun_inv_[c] = sun_[c] != 0.0f ? 1.0f / sun_[c] : 0.0f;
}

void SunSkyIntegrator::Shade(const World& world, const ShadingPoint* points, int count,
                             Rgb* radiance) const {
  const float e_sun = static_cast<float>(options_.sun_irradiance);
  const float e_sky = static_cast<float>(options_.sky_ambient);
  float cosine[kPacketSize];
  bool lit[kPacketSize];
  for (int i = 0; i < count; ++i) {
    cosine[i] = points[i].hit ? points[i].normal.dot(sun_) : 0.0f;
    lit[i] = cosine[i] > 0.0f && e_sun > 0.0f;
  }
  // Shadow rays go only to what can cast a shadow (World::shadow_scene, which
  // leaves out the flat ground and its tags: exact when the rays start more
  // than kTagLiftM off the surface), and only where the ray towards the sun
  // passes through that scene's bounds.
  const bool cull = options_.shadow_offset_m > kTagLiftM;
  RTCSceneTy* const scene = cull ? world.shadow_scene() : world.scene();
  if (options_.shadows && scene) {
    alignas(64) int valid[kPacketSize];
    alignas(64) RTCRay16 rays;
    bool any = false;
    const float offset = static_cast<float>(options_.shadow_offset_m);
    const Eigen::Vector3f& lo = world.shadow_lower();
    const Eigen::Vector3f& hi = world.shadow_upper();
    for (int i = 0; i < kPacketSize; ++i) {
      const bool on = i < count && lit[i];
      const Eigen::Vector3f o = on ? Eigen::Vector3f(points[i].p_in_nav + offset * points[i].normal)
                                   : Eigen::Vector3f::Zero();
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
      any = any || need;
      rays.org_x[i] = o.x();
      rays.org_y[i] = o.y();
      rays.org_z[i] = o.z();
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
    if (any) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      rtcOccluded16(valid, scene, &context, &rays);
      for (int i = 0; i < count; ++i) {
        if (valid[i] && rays.tfar[i] < 0.0f) lit[i] = false;
      }
    }
  }
  const Rgb sky(static_cast<float>(options_.sky_radiance));
  for (int i = 0; i < count; ++i) {
    if (!points[i].hit) {
      radiance[i] = sky;
      continue;
    }
    const float irradiance = (lit[i] ? e_sun * cosine[i] : 0.0f) + e_sky;
    radiance[i] = points[i].albedo * irradiance;
  }
}

}  // namespace geoloc::renderer
