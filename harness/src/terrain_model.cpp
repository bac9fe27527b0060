#include "geoloc/harness/terrain_model.h"

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string>

#include "geoloc/harness/imaging_module.h"
#include "geoloc/scenes/scenario_path.h"

namespace geoloc::harness {
namespace {

// What a heightmap terrain depends on: the file and every number that
// places it or presses pads into it.
std::string TerrainKey(const scenes::Scenario& s) {
  const scenes::GroundSpec& g = s.world.ground;
  std::ostringstream k;
  k.precision(17);
  k << scenes::ResolveScenarioPath(s, g.file) << '|' << g.resolution_m << '|' << g.height_scale_m
    << '|' << g.down_m << '|' << g.north_m << '|' << g.east_m;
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
  if (kind != scenes::GroundKind::kHeightmap) return nullptr;
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const scenes::Terrain>> cache;
  const std::string key = TerrainKey(s);
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[key];
  if (!slot) {
    const ImagingModule& module = Imaging();
    if (!module.load_terrain) throw ImagingModuleError("the image module reads no heightmap");
    slot = std::make_shared<const scenes::Terrain>(module.load_terrain(s));
  }
  return slot;
}

estimator::TerrainDownFunction TerrainModelFor(const scenes::Scenario& s) {
  if (std::shared_ptr<const scenes::Terrain> t = ScenarioTerrain(s)) {
    return [t](double north_m, double east_m) { return t->DownAt(north_m, east_m); };
  }
  return estimator::FlatTerrain(s.target.p_in_nav.z());
}

double SharedPlaneErrorM(const Eigen::Vector3d& uav, const Eigen::Vector3d& goi,
                         const Eigen::Vector3d& target) {
  const double h = goi.z() - uav.z();      // UAV above the GOI's plane
  const double dh = goi.z() - target.z();  // target above it
  const double d = std::hypot(target.x() - uav.x(), target.y() - uav.y());
  if (!(h - dh > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return d * dh / (h - dh);
}

}  // namespace geoloc::harness
