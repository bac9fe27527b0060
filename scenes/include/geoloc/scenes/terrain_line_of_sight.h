#pragma once
// Line of sight over the terrain function (scenes/terrain.h), without a
// renderer: does the ground rise above the straight segment from a camera
// to an object? `geoloc scenario check` (harness/feasibility.h) counts the
// frames a hill hides an object in with it.
//
// Exact for every kind with heights. A heightmap is piecewise linear: the
// segment's ground track crosses cell edges (x or y a whole number of
// samples) and cell diagonals (x - y whole, the split of Terrain::DownAt);
// between two such crossings both the segment and the ground under it are
// linear in the segment's parameter, so the ground's height above the
// segment is largest at a crossing or an end, and only those are tested
// (O(cells crossed), no sampling step). A plane or tilted plane is linear
// along the whole segment: its two ends decide. A glTF mesh's highest surface
// is linear within each triangle's footprint: each stretch of the track over
// a triangle is decided at its ends (TerrainMesh::LargestRiseAlong). Outside
// a heightmap's grid or a mesh's footprint there is no ground (nothing
// blocks there).
#include <Eigen/Core>
#include <optional>

#include "geoloc/scenes/terrain.h"

namespace geoloc::scenes {

struct TerrainSightOptions {
  // The ground must rise more than this above the segment to block it:
  // an object lying on the ground (a tag on its pad, the GOI on a plane)
  // ends its segment at the ground, and a grazing line that dips less than
  // this (the renderer lifts tags by 1 mm, renderer::kTagLiftM) still sees
  // it. Metres, >= 0.
  double tolerance_m = 1e-3;
};

// Where the ground blocks a segment: its worst point.
struct TerrainObstruction {
  Eigen::Vector3d ground_in_nav = Eigen::Vector3d::Zero();  // the ground there, NED metres
  double above_sight_m = 0.0;  // how far the ground rises above the segment there, metres, > 0
  double fraction = 0.0;       // where along the segment, 0 at `from`, 1 at `to`
};

// The ground's highest rise above the segment from `from` to `to` (NED
// metres) when it exceeds options.tolerance_m; nullopt when the segment
// clears the terrain, and always for a terrain without heights (a glTF
// ground loaded without its mesh). Throws std::invalid_argument
// for non-finite ends or options.
std::optional<TerrainObstruction> TerrainObstructs(const Terrain& terrain,
                                                   const Eigen::Vector3d& from,
                                                   const Eigen::Vector3d& to,
                                                   const TerrainSightOptions& options = {});

}  // namespace geoloc::scenes
