#pragma once
// The terrain of a scenario's `world.ground` as one function, the down
// coordinate of the ground at a north/east position (docs/conventions.md,
// "Terrain"). It is the single truth for everything that needs the ground's
// height: the mesh the renderers draw (renderer/scene_mesh.cpp triangulates
// the same grid on the same diagonal), the terrain baseline estimator, the
// tag-on-terrain checks and `geoloc scenario check`.
//
// A heightmap is piecewise linear: each grid cell is two triangles split on
// its north-west to south-east diagonal, exactly as drawn, so the height
// under any point is the rendered one (not a bilinear patch, which two flat
// triangles cannot draw). Under every tag the heightmap is pressed flat to
// the tag's down_m (a level pad over every cell the printed tag touches), so
// that a flat tag on sloping ground is never buried; the pad is part of the
// truth. Reading the file (GDAL) lives in heightmap_reader.h, outside this
// library, so that the commands that read no terrain file load no GDAL.
#include <memory>
#include <string>
#include <vector>

#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/terrain_mesh.h"

namespace geoloc::scenes {

inline constexpr int kMaxHeightmapSide = 8192;                  // samples along a side
inline constexpr long long kMaxHeightmapSamples = 2048 * 2048;  // samples in all (memory, mesh)
inline constexpr double kTagOnTerrainToleranceM = 0.01;  // stated tag down vs terrain, metres

// A heightmap's samples as read from its file: row 0 is the north edge,
// column 0 the west edge; value(r, c) = values[r * cols + c], in counts.
struct HeightSamples {
  int rows = 0;
  int cols = 0;
  double resolution_m = 0.0;  // the file's own sample spacing (GeoTIFF), 0 = none
  std::vector<double> values;
};

// A heightmap placed in NED: sample (r, c) is the vertex at
//   north = centre_north_m + ((rows - 1) / 2 - r) resolution_m,
//   east  = centre_east_m + (c - (cols - 1) / 2) resolution_m.
struct HeightGrid {
  int rows = 0;
  int cols = 0;
  double resolution_m = 1.0;
  double centre_north_m = 0.0;
  double centre_east_m = 0.0;
  std::vector<double> down_m;  // per vertex, NED down, metres

  double NorthOf(int r) const { return centre_north_m + (0.5 * (rows - 1) - r) * resolution_m; }
  double EastOf(int c) const { return centre_east_m + (c - 0.5 * (cols - 1)) * resolution_m; }
  double Down(int r, int c) const { return down_m[static_cast<size_t>(r) * cols + c]; }
  // The drawn surface at grid coordinates x (columns, east) and y (rows,
  // south), each clamped into the grid: the two triangles of each cell
  // split on its (r, c) - (r+1, c+1) diagonal. Terrain::DownAt is this at
  // x = (east - EastOf(0)) / resolution_m, y = (NorthOf(0) - north) / resolution_m;
  // the line of sight (terrain_line_of_sight.h) evaluates it in grid
  // coordinates so that the grid's edges need no round trip through metres.
  double DownAtGrid(double x, double y) const;
};

class Terrain {
 public:
  // The ground of `ground` (kind plane or tilted_plane; a heightmap needs
  // its grid: FromGrid, a glTF ground its triangles: FromMesh). A gltf
  // `ground` gives a terrain without heights.
  static Terrain FromGround(const GroundSpec& ground);
  static Terrain FromGrid(HeightGrid grid);
  // A glTF ground: the highest surface of its triangles (terrain_mesh.h;
  // renderer/gltf_terrain.h loads it). Null: no heights.
  static Terrain FromMesh(std::shared_ptr<const TerrainMesh> mesh);

  GroundKind kind() const { return kind_; }
  // Whether DownAt is defined anywhere (false for a glTF terrain without its mesh).
  bool has_heights() const { return kind_ != GroundKind::kGltf || mesh_ != nullptr; }
  // The ground's down coordinate at (north, east), NED metres; NaN outside
  // a heightmap's grid or a glTF mesh's footprint, and for a terrain
  // without heights.
  double DownAt(double north_m, double east_m) const;
  const HeightGrid& grid() const { return grid_; }
  const TerrainMesh* mesh() const { return mesh_.get(); }  // glTF only, else null

 private:
  GroundKind kind_ = GroundKind::kPlane;
  double down_m_ = 0.0;  // plane / tilted_plane: down at (north0_m_, east0_m_)
  double north0_m_ = 0.0, east0_m_ = 0.0;
  double dd_dn_ = 0.0, dd_de_ = 0.0;  // tilted_plane: gradient of down, m/m
  HeightGrid grid_;
  std::shared_ptr<const TerrainMesh> mesh_;  // gltf, shared by copies (it is immutable)
};

// The heightmap grid of `ground` from its samples: validates the samples
// (finite, sizes bounded) and places them. Throws InputError naming `where`
// (the file) and the key, and what would fix it.
HeightGrid PlaceHeightmap(const GroundSpec& ground, const HeightSamples& samples,
                          const std::string& where);

// The half-width of a tag's pad, metres: half the diagonal of the largest
// printed tag (AprilTag's circle49h12 prints 11 / 5 of size_m; 2.25 covers
// every family), so that the pad holds the print at any yaw.
inline double TagPadHalfWidthM(const TagSpec& tag) { return 1.6 * tag.size_m; }

// Presses a level pad into `grid` under every tag (see above): every vertex
// of every cell that meets the square |north - n_tag|, |east - e_tag| <=
// TagPadHalfWidthM is set to the tag's down_m.
void PressTagPads(const std::vector<TagSpec>& tags, HeightGrid* grid);

// Empty when every tag sits on `unpressed` (the terrain before pads): its
// stated down_m within kTagOnTerrainToleranceM of the terrain under its
// centre, its pad inside a heightmap's grid (on a glTF mesh: its pad's
// corners over the mesh), and, on a tilted_plane or a glTF mesh (no pads),
// no point of its pad square more than kTagLiftBoundM above the tag
// (buried). Otherwise which tag, the terrain's height there and what to
// change.
inline constexpr double kTagLiftBoundM = 0.001;  // renderer::kTagLiftM
std::string CheckTagsOnTerrain(const std::vector<TagSpec>& tags, const Terrain& unpressed);

}  // namespace geoloc::scenes
