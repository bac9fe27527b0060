#include "geoloc/scenes/terrain_line_of_sight.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geoloc::scenes {
namespace {

// The worst rise of the ground above the segment over the points tested.
class WorstRise {
 public:
  WorstRise(const Eigen::Vector3d& from, const Eigen::Vector3d& to) : from_(from), d_(to - from) {}

  // The point at `t` along the segment over ground at down `ground_down_m`.
  void Test(double t, double ground_down_m) {
    if (std::isnan(ground_down_m)) return;
    const Eigen::Vector3d p = from_ + t * d_;
    // NED: the ground is above the segment when its down is smaller.
    const double rise = p.z() - ground_down_m;
    if (!best_ || rise > best_->above_sight_m) {
      best_ = TerrainObstruction{Eigen::Vector3d(p.x(), p.y(), ground_down_m), rise, t};
    }
  }

  std::optional<TerrainObstruction> Above(double tolerance_m) const {
    if (best_ && best_->above_sight_m > tolerance_m) return best_;
    return std::nullopt;
  }

 private:
  Eigen::Vector3d from_, d_;
  std::optional<TerrainObstruction> best_;
};

// Clips [*lo, *hi] to where s0 + t ds lies in [0, max] (Liang-Barsky);
// false when nothing is left.
bool Clip(double s0, double ds, double max, double* lo, double* hi) {
  if (ds == 0.0) return s0 >= 0.0 && s0 <= max;
  double t0 = (0.0 - s0) / ds, t1 = (max - s0) / ds;
  if (t0 > t1) std::swap(t0, t1);
  *lo = std::max(*lo, t0);
  *hi = std::min(*hi, t1);
  return *lo <= *hi;
}

// Calls test(t) at every t in [lo, hi] where s0 + t ds is a whole number.
template <class Test>
void EachWholeCrossing(double s0, double ds, double lo, double hi, const Test& test) {
  if (ds == 0.0) return;  // s constant: no kink along this family
  const double a = s0 + lo * ds, b = s0 + hi * ds;
  const double first = std::ceil(std::min(a, b)), last = std::floor(std::max(a, b));
  for (double k = first; k <= last; k += 1.0) test((k - s0) / ds);
}

}  // namespace

std::optional<TerrainObstruction> TerrainObstructs(const Terrain& terrain,
                                                   const Eigen::Vector3d& from,
                                                   const Eigen::Vector3d& to,
                                                   const TerrainSightOptions& options) {
  if (!from.allFinite() || !to.allFinite()) {
    throw std::invalid_argument("TerrainObstructs: the segment's ends must be finite");
  }
  if (!(options.tolerance_m >= 0.0 && std::isfinite(options.tolerance_m))) {
    throw std::invalid_argument("TerrainSightOptions.tolerance_m must be finite and >= 0");
  }
  if (!terrain.has_heights()) return std::nullopt;
  if (const TerrainMesh* mesh = terrain.mesh()) {
    // The highest surface is linear within each triangle: the mesh decides
    // each triangle's stretch of the track at its ends.
    double fraction = 0.0;
    const std::optional<double> rise = mesh->LargestRiseAlong(from, to, &fraction);
    if (!rise || !(*rise > options.tolerance_m)) return std::nullopt;
    const Eigen::Vector3d p = from + fraction * (to - from);
    return TerrainObstruction{Eigen::Vector3d(p.x(), p.y(), p.z() - *rise), *rise, fraction};
  }
  WorstRise worst(from, to);
  if (terrain.kind() != GroundKind::kHeightmap) {
    // A plane is linear along the segment: its ends hold the extremes.
    for (const double t : {0.0, 1.0}) {
      const Eigen::Vector3d p = from + t * (to - from);
      worst.Test(t, terrain.DownAt(p.x(), p.y()));
    }
    return worst.Above(options.tolerance_m);
  }
  const HeightGrid& g = terrain.grid();
  // Grid coordinates along the segment: x = x0 + t dx (columns), y = y0 + t dy (rows).
  const double x0 = (from.y() - g.EastOf(0)) / g.resolution_m;
  const double y0 = (g.NorthOf(0) - from.x()) / g.resolution_m;
  const double dx = (to.y() - from.y()) / g.resolution_m;
  const double dy = -(to.x() - from.x()) / g.resolution_m;
  double lo = 0.0, hi = 1.0;
  if (!Clip(x0, dx, g.cols - 1.0, &lo, &hi) || !Clip(y0, dy, g.rows - 1.0, &lo, &hi)) {
    return std::nullopt;  // the ground track misses the map: no ground under it
  }
  const auto test = [&](double t) {
    t = std::clamp(t, lo, hi);
    worst.Test(t, g.DownAtGrid(x0 + t * dx, y0 + t * dy));
  };
  test(lo);
  test(hi);
  EachWholeCrossing(x0, dx, lo, hi, test);            // column edges
  EachWholeCrossing(y0, dy, lo, hi, test);            // row edges
  EachWholeCrossing(x0 - y0, dx - dy, lo, hi, test);  // the cells' diagonals
  return worst.Above(options.tolerance_m);
}

}  // namespace geoloc::scenes
