#pragma once
// Integrator stage: the radiance towards the camera at each primary hit.
// It shades packets of points (up to kPacketSize) so that its shadow rays
// can go to Embree as packets too.
#include <Eigen/Core>
#include <string>

#include "geoloc/renderer/embree_scene.h"
#include "geoloc/renderer/sun_sky.h"
#include "geoloc/renderer/texture.h"

namespace geoloc::renderer {

constexpr int kPacketSize = 16;  // rays per Embree packet (rtcIntersect16)

struct ShadingPoint {
  bool hit = false;                                    // false: the ray met the sky
  Eigen::Vector3f p_in_nav = Eigen::Vector3f::Zero();  // hit point, NED metres
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();    // unit, facing the incoming ray
  Rgb albedo;                                          // footprint-filtered reflectance
};

// A packet of grey shading points in structure-of-arrays form (the
// renderer's fast path for grey worlds). Lanes whose bit is clear in the
// hit mask met the sky; their entries are ignored.
struct ShadingLanes {
  alignas(64) float p_in_nav[3][kPacketSize];  // hit points, NED metres
  alignas(64) float normal[3][kPacketSize];    // unit, facing the incoming ray
  alignas(64) float albedo[kPacketSize];       // footprint-filtered grey reflectance
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Radiance (unitless, 1 = full scale at exposure 1) for `count` points.
  virtual void Shade(const EmbreeScene& world, const ShadingPoint* points, int count,
                     Rgb* radiance) const = 0;
  // Grey radiance of the first `count` lanes; `hits` has bit i set where
  // lane i met a surface. The default goes through Shade().
  virtual void ShadeGrey(const EmbreeScene& world, const ShadingLanes& lanes, unsigned hits,
                         int count, float* radiance) const;
};

// The ray tracer's shading of the SunSky light (sun_sky.h): V by shadow
// rays towards the sun, traced in packets.
class SunSkyIntegrator final : public Integrator {
 public:
  explicit SunSkyIntegrator(const SunSkyOptions& options);
  void Shade(const EmbreeScene& world, const ShadingPoint* points, int count,
             Rgb* radiance) const override;
  void ShadeGrey(const EmbreeScene& world, const ShadingLanes& lanes, unsigned hits, int count,
                 float* radiance) const override;
  const Eigen::Vector3f& sun_in_nav() const { return sun_; }

 private:
  // Of the lanes in `facing` (surfaces that face the sun), those the sun
  // reaches: all of them without shadows, else those whose occlusion ray
  // towards the sun meets nothing.
  unsigned SunVisible(const EmbreeScene& world, const float (*p_in_nav)[kPacketSize],
                      const float (*normal)[kPacketSize], unsigned facing) const;

  SunSkyOptions options_;
  Eigen::Vector3f sun_;    // unit vector towards the sun, NED
  float sun_inv_[3] = {};  // 1 / sun_ per axis (0 where sun_ is 0)
};

}  // namespace geoloc::renderer
