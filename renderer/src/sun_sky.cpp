#include "geoloc/renderer/sun_sky.h"

#include <cmath>

namespace geoloc::renderer {
namespace {
constexpr double kPi = 3.14159265358979323846;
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

Eigen::Vector3f SunInNav(const SunSkyOptions& options) {
  const double az = options.sun_azimuth_deg * kPi / 180.0;
  const double el = options.sun_elevation_deg * kPi / 180.0;
  return Eigen::Vector3f(static_cast<float>(std::cos(el) * std::cos(az)),
                         static_cast<float>(std::cos(el) * std::sin(az)),
                         static_cast<float>(-std::sin(el)));
}

SunSkyOptions SunSkyOptionsFor(const scenes::RenderSpec& r) {
  SunSkyOptions o;
  o.sun_azimuth_deg = r.sun_azimuth_deg;
  o.sun_elevation_deg = r.sun_elevation_deg;
  o.sun_irradiance = r.sun_irradiance;
  o.sky_ambient = r.sky_ambient;
  o.shadows = r.shadows;
  return o;
}

}  // namespace geoloc::renderer
