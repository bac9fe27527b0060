#pragma once
// The scenario's terrain as the estimators and the reports see it
// (scenes/terrain.h is the truth; this picks the model each consumer gets).
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "geoloc/estimator/terrain_geolocation.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/terrain.h"

namespace geoloc::harness {

// The terrain of a tilted_plane, heightmap or glTF world, tag pads pressed
// (a heightmap's); nullptr for a plane ground and for a scenario without a
// world. A heightmap or glTF file is read once per (file, placement, tags)
// through the image module (harness/imaging_module.h: GDAL and the glTF
// reader live there) and shared. Throws scenes::InputError for a bad file
// or a tag off the terrain.
std::shared_ptr<const scenes::Terrain> ScenarioTerrain(const scenes::Scenario& scenario);

// The terrain model of the `terrain` baseline: the scenario's terrain
// (ScenarioTerrain) where it has one, else the flat ground through the
// target (the baseline's model before terrains, exact for a flat world).
estimator::TerrainDownFunction TerrainModelFor(const scenes::Scenario& scenario);
// The same with the flat ground at `flat_down_m` (a target's down at its
// frame: each target's own flat ground, as the primary's is its own).
estimator::TerrainDownFunction TerrainModelFor(const scenes::Scenario& scenario,
                                               double flat_down_m);
// The same from ScenarioTerrain's result, looked up once (a loop over
// frames must not build its cache key per frame); null: the flat ground.
estimator::TerrainDownFunction TerrainModelFor(std::shared_ptr<const scenes::Terrain> terrain,
                                               double flat_down_m);

// The paper method assumes the target lies on the GOI's ground plane (eqs
// (17)-(18)). For a target `target_above_goi_m` above that plane (GOI down -
// target down) seen from `uav_in_nav`, the ray through the target meets the
// GOI's plane this far beyond the target, horizontally, metres:
//   d * dh / (H - dh), d the horizontal range to the target, H the UAV's
// height above the GOI's plane. None when the UAV is not above the target
// (the ray never meets the GOI's plane beyond it).
std::optional<double> SharedPlaneErrorM(const Eigen::Vector3d& uav_in_nav,
                                        const Eigen::Vector3d& goi_in_nav,
                                        const Eigen::Vector3d& target_in_nav);

// report.md's and report.html's sentence on it: "" when the target shares
// the GOI's plane (within 1 mm), was not in view at the shot, or the truth
// is unknown. Seen from the true UAV position at the shot frame (the
// measured one when the run knows no camera pose).
std::string SharedPlaneNote(const scenes::Scenario& scenario, const Observations& obs);

}  // namespace geoloc::harness
