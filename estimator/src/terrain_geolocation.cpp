#include "geoloc/estimator/terrain_geolocation.h"

#include <cmath>
#include <sstream>

#include "geoloc/estimator/geolocation_equation.h"

namespace geoloc::estimator {

std::string TerrainRayCastOptions::Check() const {
  if (!std::isfinite(terrain_height_error_m)) {
    return "TerrainRayCastOptions.terrain_height_error_m must be finite";
  }
  if (!std::isfinite(yaw_bias_rad)) return "TerrainRayCastOptions.yaw_bias_rad must be finite";
  if (!(step_m > 0.0) || !std::isfinite(step_m)) return "TerrainRayCastOptions.step_m must be > 0";
  if (!(max_range_m > step_m) || !std::isfinite(max_range_m)) {
    return "TerrainRayCastOptions.max_range_m must be finite and > step_m";
  }
  if (!(tolerance_m > 0.0)) return "TerrainRayCastOptions.tolerance_m must be > 0";
  if (max_refinements < 1) return "TerrainRayCastOptions.max_refinements must be >= 1";
  return "";
}

TerrainDownFunction FlatTerrain(double down_m) {
  return [down_m](double, double) { return down_m; };
}

TargetFix LocateTargetOnTerrain(const Bearing& target_bearing,
                                const Eigen::Matrix3d& R_body_from_camera,
                                const TerrainDownFunction& terrain_down_m,
                                const TerrainRayCastOptions& options) {
  TargetFix fix;
  auto fail = [&fix](Status s, const std::string& m) {
    fix.status = s;
    fix.message = "terrain ray cast: " + m;
    fix.p_in_nav.setZero();
    return fix;
  };
  if (std::string bad = options.Check(); !bad.empty()) return fail(Status::kInvalidInput, bad);
  if (!terrain_down_m) return fail(Status::kInvalidInput, "no terrain function");
  const Eigen::Vector3d origin = target_bearing.nav.p_in_nav;
  const Eigen::Vector3d d =
      RayInNav(target_bearing, R_body_from_camera, options.yaw_bias_rad).normalized();
  if (!origin.allFinite() || !d.allFinite()) {
    return fail(Status::kInvalidInput, "the bearing is not finite");
  }
  // f(s) = height of the ray above the terrain: > 0 above, <= 0 at or below.
  bool finite = true;
  auto f = [&](double s) {
    const Eigen::Vector3d p = origin + s * d;
    const double t = terrain_down_m(p.x(), p.y()) - options.terrain_height_error_m;
    if (!std::isfinite(t)) finite = false;
    return t - p.z();
  };
  double s0 = 0.0, f0 = f(0.0);
  if (!finite) return fail(Status::kInvalidInput, "the terrain is not finite under the UAV");
  if (!(f0 > 0.0)) {
    std::ostringstream m;
    m << "the UAV (down " << origin.z() << " m) is at or below the terrain (" << f0
      << " m above it)";
    return fail(Status::kRayAboveHorizon, m.str());
  }
  double s1 = 0.0, f1 = f0;
  bool bracketed = false;
  while (s0 < options.max_range_m) {
    s1 = std::min(s0 + options.step_m, options.max_range_m);
    f1 = f(s1);
    if (!finite) return fail(Status::kInvalidInput, "the terrain is not finite along the ray");
    if (f1 <= 0.0) {
      bracketed = true;
      break;
    }
    s0 = s1;
    f0 = f1;
  }
  if (!bracketed) {
    std::ostringstream m;
    m << "the ray (" << std::atan2(d.z(), d.head<2>().norm()) * 180.0 / M_PI
      << " deg below the horizon) meets no terrain within " << options.max_range_m << " m";
    return fail(Status::kNoIntersection, m.str());
  }
  // Illinois regula falsi on [s0, s1] with f0 > 0 >= f1.
  double s = s1;
  int side = 0;
  for (int it = 0; it < options.max_refinements && s1 - s0 > options.tolerance_m; ++it) {
    s = s0 + (s1 - s0) * f0 / (f0 - f1);
    const double fs = f(s);
    if (!finite) return fail(Status::kInvalidInput, "the terrain is not finite along the ray");
    if (fs == 0.0) {
      s0 = s1 = s;
      break;
    }
    if (fs > 0.0) {
      s0 = s;
      f0 = fs;
      if (side == +1) f1 *= 0.5;
      side = +1;
    } else {
      s1 = s;
      f1 = fs;
      if (side == -1) f0 *= 0.5;
      side = -1;
    }
    // A linear patch lands exactly on the crossing: stop when the update is exact.
    if (std::abs(fs) <= 1e-12 * (1.0 + std::abs(origin.z()))) {
      s0 = s1 = s;
      break;
    }
  }
  fix.p_in_nav = origin + s * d;
  return fix;
}

}  // namespace geoloc::estimator
