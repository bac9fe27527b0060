#pragma once
// The height function of a triangle-mesh ground (world.ground.kind: gltf):
// the highest surface under a north/east point, that is where a ray cast
// straight down from above first meets the mesh, found through a 2-D grid
// index over the triangles' north/east extents. It makes a glTF ground a
// terrain like a heightmap (scenes/terrain.h: Terrain::FromMesh): the tag
// checks, the terrain baseline and the line of sight use it. Loading the
// glTF file is the renderer's (renderer/gltf_terrain.h); this holds only
// triangles, so that the scenes library needs no glTF reader.
//
// Triangles seen edge-on from above (vertical walls) have no area under any
// point and are left out: the triangles around them give the surface. A
// point outside every triangle's footprint has no ground (nullopt; NaN
// through Terrain::DownAt), as off a heightmap's grid.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace geoloc::scenes {

class TerrainMesh {
 public:
  // Index entries (triangle references over all grid cells) at most this
  // many times the triangle count (and at least 4 M): a mesh of large,
  // overlapping triangles gets a coarser grid, not a quadratic index.
  static constexpr long long kMaxEntriesPerTriangle = 8;
  static constexpr int kMaxCellsPerSide = 4096;

  // `positions` NED metres, three `indices` a triangle (each < positions.size()).
  // Throws std::invalid_argument for an index out of range or a non-finite
  // position, naming it.
  TerrainMesh(std::vector<Eigen::Vector3d> positions, std::vector<std::uint32_t> indices);

  // The highest surface's down (the smallest) at (north, east); nullopt off the mesh.
  std::optional<double> DownAt(double north_m, double east_m) const;

  // The highest surface over the square |north - n|, |east - e| <= half_m:
  // its smallest down (exact: each triangle's plane is evaluated at the
  // corners of its footprint clipped to the square); nullopt when no
  // triangle's footprint meets the square.
  std::optional<double> HighestDownOver(double north_m, double east_m, double half_m) const;

  // The segment from `from` to `to` against the surface: the largest
  // (segment's down - surface's down), where the surface is above the
  // segment by the most, at `*fraction` along it; nullopt when no part of
  // the segment's ground track is over the mesh. Exact: along the track the
  // surface is linear within each triangle, so each triangle's stretch is
  // decided at its two ends.
  std::optional<double> LargestRiseAlong(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                         double* fraction) const;

  size_t triangle_count() const { return tris_.size(); }  // those with a footprint
  int cells_north() const { return cells_n_; }
  int cells_east() const { return cells_e_; }

 private:
  // One triangle: its vertices (north, east, down) and footprint bounds.
  struct Tri {
    Eigen::Vector3d p[3];
    double n_lo, n_hi, e_lo, e_hi;
  };
  // The down of t's plane at (n, e), and whether (n, e) lies in its
  // footprint (within a relative 1e-12 of its edges: rounding, so that a
  // point on a shared edge is on both triangles).
  static double PlaneDown(const Tri& t, double n, double e, bool* inside);
  // The cells covering [n0, n1] x [e0, e1] (clamped to the grid), and f on
  // every triangle listed in them (a triangle may come more than once).
  template <class F>
  void ForEachIn(double n0, double n1, double e0, double e1, const F& f) const;

  std::vector<Tri> tris_;
  double n0_ = 0.0, e0_ = 0.0;          // the grid's south-west corner
  double cell_n_ = 1.0, cell_e_ = 1.0;  // cell size, metres
  int cells_n_ = 0, cells_e_ = 0;
  std::vector<std::uint32_t> start_;  // per cell (north-major), into entries_; one more at the end
  std::vector<std::uint32_t> entries_;
};

}  // namespace geoloc::scenes
