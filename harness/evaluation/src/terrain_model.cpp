#include "geoloc/harness/evaluation/terrain_model.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/scenario_path.h"

namespace geoloc::harness {
namespace {

// What a heightmap or glTF terrain depends on: the file and every number
// that places it or presses pads into it (or, on a mesh, checks tags on it).
std::string TerrainKey(const scenes::Scenario& s) {
  const scenes::GroundSpec& g = s.world.ground;
  std::ostringstream k;
  k.precision(17);
  const bool gltf = g.kind == scenes::GroundKind::kGltf;
  k << (gltf ? "gltf:" : "map:") << scenes::ResolveScenarioPath(s, gltf ? g.gltf : g.file) << '|'
    << g.resolution_m << '|' << g.height_scale_m << '|' << g.down_m << '|' << g.north_m << '|'
    << g.east_m;
  for (const scenes::TagSpec& t : s.world.tags) {
    k << '|' << t.size_m << ',' << t.p_in_nav.x() << ',' << t.p_in_nav.y() << ',' << t.p_in_nav.z();
  }
  return k.str();
}

}  // namespace

std::shared_ptr<const scenes::Terrain> ScenarioTerrain(const scenes::Scenario& s) {
  if (!s.has_world) return nullptr;
  const scenes::GroundKind kind = s.world.ground.kind;
  if (kind == scenes::GroundKind::kTiltedPlane) {
    return std::make_shared<const scenes::Terrain>(scenes::Terrain::FromGround(s.world.ground));
  }
  if (kind != scenes::GroundKind::kHeightmap && kind != scenes::GroundKind::kGltf) return nullptr;
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const scenes::Terrain>> cache;
  const std::string key = TerrainKey(s);
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[key];
  if (!slot) {
    const ImagingModule& module = Imaging();
    if (!module.load_terrain) throw ImagingModuleError("the image module reads no terrain file");
    slot = std::make_shared<const scenes::Terrain>(module.load_terrain(s));
  }
  return slot;
}

estimator::TerrainDownFunction TerrainModelFor(const scenes::Scenario& s) {
  return TerrainModelFor(s, s.target.p_in_nav.z());
}

estimator::TerrainDownFunction TerrainModelFor(const scenes::Scenario& s, double flat_down_m) {
  return TerrainModelFor(ScenarioTerrain(s), flat_down_m);
}

estimator::TerrainDownFunction TerrainModelFor(std::shared_ptr<const scenes::Terrain> terrain,
                                               double flat_down_m) {
  if (terrain) {
    return [terrain](double north_m, double east_m) { return terrain->DownAt(north_m, east_m); };
  }
  return estimator::FlatTerrain(flat_down_m);
}

std::optional<double> SharedPlaneErrorM(const Eigen::Vector3d& uav, const Eigen::Vector3d& goi,
                                        const Eigen::Vector3d& target) {
  const double h = goi.z() - uav.z();      // UAV above the GOI's plane
  const double dh = goi.z() - target.z();  // target above it
  const double d = std::hypot(target.x() - uav.x(), target.y() - uav.y());
  if (!(h - dh > 0.0)) return std::nullopt;
  return d * dh / (h - dh);
}

std::string SharedPlaneNote(const scenes::Scenario& s, const Observations& obs) {
  // The paper method's target lies on the GOI's ground plane (eqs (17)-(18)):
  // a target off that plane (terrain, a raised target) has this error by
  // construction, whatever the calibration.
  Eigen::Vector3d uav_at_shot = obs.target_bearing.nav.p_in_nav;
  if (obs.truth_known.camera_pose) {
    double best = std::numeric_limits<double>::infinity();
    for (const FrameObservation& f : obs.frames) {
      if (std::abs(f.time_s - obs.target_shot_time_s) < best) {
        best = std::abs(f.time_s - obs.target_shot_time_s);
        uav_at_shot = f.truth.p_in_nav;
      }
    }
  }
  const Eigen::Vector3d target = s.target.PositionAt(obs.target_shot_time_s);
  const double above_goi_m = s.goi.p_in_nav.z() - target.z();
  if (!obs.truth_known.points || !obs.target_in_view || !(std::abs(above_goi_m) > 1e-3)) {
    return "";
  }
  const std::optional<double> e = SharedPlaneErrorM(uav_at_shot, s.goi.p_in_nav, target);
  std::ostringstream o;
  o << std::fixed << std::setprecision(2)
    << "Shared ground plane (eqs (17)-(18)): the target stands " << above_goi_m
    << " m above the GOI; the paper method puts it on the GOI's plane, ";
  if (e) {
    o << *e
      << " m horizontally beyond the target as seen from the shot pose (the error this "
         "assumption predicts; the terrain baseline casts onto the scenario's terrain).";
  } else {
    o << "which the ray from the shot pose never meets: the UAV is not above the target "
         "(the terrain baseline casts onto the scenario's terrain).";
  }
  return o.str();
}

}  // namespace geoloc::harness
