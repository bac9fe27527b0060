#pragma once
// The light every backend shades with (docs/renderer.md, "Light"): Lambertian
// surfaces lit by a directional sun, optionally shadowed, plus a uniform sky
// ambient term,
//   L = albedo * (E_sun * max(0, n . s) * V + E_sky),
// and a sky radiance for rays that meet nothing. Backend-neutral: the ray
// tracer's integrator and the rasteriser's vertex colours both read these.
#include <Eigen/Core>
#include <string>

#include "geoloc/scenes/scenario.h"

namespace geoloc::renderer {

struct SunSkyOptions {
  double sun_azimuth_deg = 135.0;   // direction to the sun, degrees clockwise from north
  double sun_elevation_deg = 50.0;  // degrees above the horizon, (0, 90]
  double sun_irradiance = 0.8;      // on a surface facing the sun, unitless
  double sky_ambient = 0.35;        // uniform sky irradiance, unitless
  double sky_radiance = 0.9;        // what a ray that misses everything sees, unitless
  bool shadows = true;              // occlusion towards the sun
  double shadow_offset_m = 2e-3;    // shadow rays start this far off the surface, metres
  std::string Check() const;        // empty when valid
};

// The unit vector towards the sun, NED (s above), in the float the
// backends shade with.
Eigen::Vector3f SunInNav(const SunSkyOptions& options);

// The scenario's `render:` light.
SunSkyOptions SunSkyOptionsFor(const scenes::RenderSpec& render);

}  // namespace geoloc::renderer
