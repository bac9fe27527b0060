#pragma once
// The terrain-model baseline (as OpenAthena does): cast the bearing's ray
// from the measured pose, with the raw (biased) yaw unless told otherwise,
// onto a terrain model, and take the first crossing as the target.
//
// With a flat terrain at the target's down coordinate this is the usual
// approach of target_geolocation.h (eq (17) with the raw yaw) exactly.
#include <Eigen/Core>
#include <functional>
#include <string>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/status.h"
#include "geoloc/estimator/target_geolocation.h"

namespace geoloc::estimator {

// The terrain's down coordinate (NED metres, positive below the origin) at a
// north/east position (metres). Must be finite wherever the ray passes.
using TerrainDownFunction = std::function<double(double north_m, double east_m)>;

struct TerrainRayCastOptions {
  // The model's error: the terrain used is terrain_down(n, e) - this, i.e.
  // a positive error is a model that reads the ground higher than it is, metres.
  double terrain_height_error_m = 0.0;
  double yaw_bias_rad = 0.0;    // subtracted from the measured yaw (0: the raw yaw), radians
  double step_m = 1.0;          // march step along the ray; smaller than terrain features, metres
  double max_range_m = 5000.0;  // give up (kNoIntersection) beyond this slant range, metres
  double tolerance_m = 1e-9;    // bracket width at which the crossing is accepted, metres
  int max_refinements = 200;    // cap on the bracket refinement steps
  std::string Check() const;    // empty when valid
};

// The first point along the ray p_v + s d (s > 0, d the unit ray) where it
// passes below the terrain: march in `step_m`, then refine the bracketing
// step with the Illinois variant of regula falsi (exact in one step for a
// planar terrain patch). Failures: kInvalidInput (options, a non-finite
// terrain value), kRayAboveHorizon (starts below the terrain), kNoIntersection
// (none within max_range_m).
TargetFix LocateTargetOnTerrain(const Bearing& target_bearing,
                                const Eigen::Matrix3d& R_body_from_camera,
                                const TerrainDownFunction& terrain_down_m,
                                const TerrainRayCastOptions& options = {});

// A flat terrain at `down_m`.
TerrainDownFunction FlatTerrain(double down_m);

}  // namespace geoloc::estimator
