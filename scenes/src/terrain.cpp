#include "geoloc/scenes/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/message_number.h"

namespace geoloc::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) { return MessageNumber(v, 6); }

}  // namespace

Terrain Terrain::FromGround(const GroundSpec& ground) {
  Terrain t;
  t.kind_ = ground.kind;
  t.down_m_ = ground.down_m;
  if (ground.kind == GroundKind::kTiltedPlane) {
    t.north0_m_ = ground.north_m;
    t.east0_m_ = ground.east_m;
    // Down grows by tan(slope) per metre towards the aspect (downhill).
    const double g = std::tan(ground.slope_deg * kPi / 180.0);
    const double a = ground.aspect_deg * kPi / 180.0;
    t.dd_dn_ = g * std::cos(a);
    t.dd_de_ = g * std::sin(a);
  }
  return t;
}

Terrain Terrain::FromMesh(std::shared_ptr<const TerrainMesh> mesh) {
  Terrain t;
  t.kind_ = GroundKind::kGltf;
  t.mesh_ = std::move(mesh);
  return t;
}

Terrain Terrain::FromGrid(HeightGrid grid) {
  Terrain t;
  t.kind_ = GroundKind::kHeightmap;
  t.grid_ = std::move(grid);
  return t;
}

double Terrain::DownAt(double north_m, double east_m) const {
  switch (kind_) {
    case GroundKind::kPlane:
      return down_m_;
    case GroundKind::kTiltedPlane:
      return down_m_ + dd_dn_ * (north_m - north0_m_) + dd_de_ * (east_m - east0_m_);
    case GroundKind::kGltf:
      if (mesh_) return mesh_->DownAt(north_m, east_m).value_or(kNaN);
      return kNaN;
    case GroundKind::kHeightmap:
      break;
  }
  const HeightGrid& g = grid_;
  // Grid coordinates: x along columns (east), y along rows (south).
  const double x = (east_m - g.EastOf(0)) / g.resolution_m;
  const double y = (g.NorthOf(0) - north_m) / g.resolution_m;
  if (!(x >= 0.0 && y >= 0.0 && x <= g.cols - 1 && y <= g.rows - 1)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return g.DownAtGrid(x, y);
}

double HeightGrid::DownAtGrid(double x, double y) const {
  if (std::isnan(x) || std::isnan(y)) return std::numeric_limits<double>::quiet_NaN();
  x = std::clamp(x, 0.0, cols - 1.0);
  y = std::clamp(y, 0.0, rows - 1.0);
  const int c = std::min(static_cast<int>(x), cols - 2);
  const int r = std::min(static_cast<int>(y), rows - 2);
  const double u = x - c, v = y - r;
  const double ha = Down(r, c), hb = Down(r, c + 1);
  const double hc = Down(r + 1, c), hd = Down(r + 1, c + 1);
  // The cell's two triangles, split on the diagonal a (r, c) - d (r+1, c+1),
  // as renderer/scene_mesh.cpp draws them: a-b-d above it (u >= v), a-c-d below.
  if (u >= v) return ha + u * (hb - ha) + v * (hd - hb);
  return ha + v * (hc - ha) + u * (hd - hc);
}

HeightGrid PlaceHeightmap(const GroundSpec& ground, const HeightSamples& samples,
                          const std::string& where) {
  const std::string at = where + ": world.ground.file: ";
  if (samples.rows < 2 || samples.cols < 2 || samples.rows > kMaxHeightmapSide ||
      samples.cols > kMaxHeightmapSide ||
      static_cast<long long>(samples.rows) * samples.cols > kMaxHeightmapSamples) {
    throw InputError(at + "the heightmap is " + std::to_string(samples.cols) + " x " +
                     std::to_string(samples.rows) + " samples; it must have 2.." +
                     std::to_string(kMaxHeightmapSide) + " along each side and at most " +
                     std::to_string(kMaxHeightmapSamples) +
                     " in all: resample it (e.g. gdal_translate -outsize)");
  }
  if (samples.values.size() != static_cast<size_t>(samples.rows) * samples.cols) {
    throw InputError(at + "the reader returned " + std::to_string(samples.values.size()) +
                     " values for " + std::to_string(samples.rows) + " x " +
                     std::to_string(samples.cols) + " samples");
  }
  double resolution = ground.resolution_m;
  if (samples.resolution_m > 0.0) {
    if (resolution > 0.0 && std::abs(resolution - samples.resolution_m) > 1e-9 * resolution) {
      throw InputError(where + ": world.ground.resolution_m: " + Num(resolution) +
                       " m differs from the GeoTIFF's own pixel size, " +
                       Num(samples.resolution_m) +
                       " m; remove resolution_m (or resample the file)");
    }
    resolution = samples.resolution_m;
  }
  if (!(resolution > 0.0 && std::isfinite(resolution))) {
    throw InputError(where +
                     ": world.ground.resolution_m: the heightmap has no pixel size of its "
                     "own; give world.ground.resolution_m, metres between samples, > 0");
  }
  HeightGrid g;
  g.rows = samples.rows;
  g.cols = samples.cols;
  g.resolution_m = resolution;
  g.centre_north_m = ground.north_m;
  g.centre_east_m = ground.east_m;
  g.down_m.resize(samples.values.size());
  for (size_t i = 0; i < samples.values.size(); ++i) {
    const double d = ground.down_m - ground.height_scale_m * samples.values[i];
    if (!std::isfinite(d)) {
      const size_t r = i / samples.cols, c = i % samples.cols;
      throw InputError(at + "sample (row " + std::to_string(r) + ", column " + std::to_string(c) +
                       ") is " + Num(samples.values[i]) +
                       ", not a finite height; fill the holes (e.g. gdal_fillnodata.py) first");
    }
    g.down_m[i] = d;
  }
  return g;
}

void PressTagPads(const std::vector<TagSpec>& tags, HeightGrid* grid) {
  HeightGrid& g = *grid;
  for (const TagSpec& t : tags) {
    const double half = TagPadHalfWidthM(t);
    // The grid coordinates of the pad square; every vertex of a cell that
    // meets it: floor of the low edge to ceil of the high edge.
    const double x0 = (t.p_in_nav.y() - half - g.EastOf(0)) / g.resolution_m;
    const double x1 = (t.p_in_nav.y() + half - g.EastOf(0)) / g.resolution_m;
    const double y0 = (g.NorthOf(0) - (t.p_in_nav.x() + half)) / g.resolution_m;
    const double y1 = (g.NorthOf(0) - (t.p_in_nav.x() - half)) / g.resolution_m;
    const int c0 = std::max(0, static_cast<int>(std::floor(std::max(x0, -1.0))));
    const int c1 = std::min(g.cols - 1, static_cast<int>(std::ceil(std::min(x1, 1.0 * g.cols))));
    const int r0 = std::max(0, static_cast<int>(std::floor(std::max(y0, -1.0))));
    const int r1 = std::min(g.rows - 1, static_cast<int>(std::ceil(std::min(y1, 1.0 * g.rows))));
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) g.down_m[static_cast<size_t>(r) * g.cols + c] = t.p_in_nav.z();
    }
  }
}

std::string CheckTagsOnTerrain(const std::vector<TagSpec>& tags, const Terrain& unpressed) {
  // A plane ground keeps its old meaning: tags may float above it (a target
  // raised on a box, tests/harness/evaluation/target_height_test.cpp).
  if (!unpressed.has_heights() || unpressed.kind() == GroundKind::kPlane) return "";
  for (size_t i = 0; i < tags.size(); ++i) {
    const TagSpec& t = tags[i];
    const std::string at = "world.tags[" + std::to_string(i) + "]";
    const double n = t.p_in_nav.x(), e = t.p_in_nav.y();
    const double here = unpressed.DownAt(n, e);
    const double half = TagPadHalfWidthM(t);
    if (unpressed.kind() == GroundKind::kHeightmap || unpressed.kind() == GroundKind::kGltf) {
      const bool mesh = unpressed.kind() == GroundKind::kGltf;
      for (const double dn : {-half, half}) {
        for (const double de : {-half, half}) {
          if (std::isnan(unpressed.DownAt(n + dn, e + de))) {
            return at + " at north " + Num(n) + ", east " + Num(e) + " m: its pad (" +
                   Num(2 * half) + " m square) leaves " +
                   (mesh ? "the glTF ground's mesh; move the tag onto the mesh"
                         : "the heightmap's grid; move the tag onto the map");
          }
        }
      }
    }
    if (!(std::abs(t.p_in_nav.z() - here) <= kTagOnTerrainToleranceM)) {
      return at + ".down_m is " + Num(t.p_in_nav.z()) + " m but the terrain under its centre (" +
             Num(n) + ", " + Num(e) + ") lies at down " + Num(here) + " m (tolerance " +
             Num(kTagOnTerrainToleranceM) + " m); set down_m: " + Num(here);
    }
    if (unpressed.kind() == GroundKind::kTiltedPlane) {
      // A flat tag on a slope: the plane rises |grad| per metre, so within
      // the pad's radius (which holds any printed tag at any yaw) by at most this.
      const double grad =
          std::hypot(unpressed.DownAt(n + 1.0, e) - here, unpressed.DownAt(n, e + 1.0) - here);
      const double rise = grad * half;
      if (rise > kTagLiftBoundM) {
        return at + ": the tilted_plane rises up to " + Num(rise) +
               " m above this flat tag within " + Num(half) +
               " m of its centre, burying part of it; a tag on a tilted_plane needs a slope "
               "below " +
               Num(std::atan(kTagLiftBoundM / half) * 180.0 / kPi) +
               " deg; use kind: heightmap (which presses a level pad under each tag)";
      }
    }
    if (unpressed.kind() == GroundKind::kGltf) {
      // A mesh is drawn as it is (no pads): its highest point over the
      // pad square, exactly, must not bury the flat tag.
      const std::optional<double> top = unpressed.mesh()->HighestDownOver(n, e, half);
      const double rise = top ? t.p_in_nav.z() - *top : 0.0;
      if (rise > kTagLiftBoundM) {
        return at + ": the glTF ground rises up to " + Num(rise) +
               " m above this flat tag within its " + Num(2 * half) +
               " m pad square, burying part of it; give the mesh a level patch at down " +
               Num(t.p_in_nav.z()) + " m under the tag (half-width " + Num(half) +
               " m), or move the tag";
      }
    }
  }
  return "";
}

}  // namespace geoloc::scenes
