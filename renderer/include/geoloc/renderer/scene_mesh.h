#pragma once
// The scene of a scenario's `world:` block, built once and drawn by every
// image backend (docs/renderer.md, "Scene"): the ground (a flat textured
// plane or a glTF terrain), AprilTag quads and extra glTF models, as
// triangle meshes in our own buffers, with their texture mappings and the
// tags' analytic geometry. A backend only turns this into its own
// structures (Embree's BVH, GL vertex arrays).
//
// Tags lie flat, face up, at their centre; `size_m` is the edge of the black
// border square (the quad the detector finds); the whole printed tag with its
// white margin is total_width / width_at_border times larger. With yaw 0 the
// printed image's top edge faces north and its right edge east. The tag
// surface is lifted kTagLiftM above its `down_m` so that it never shares a
// plane with the ground; the tag positions reported here (and in the
// sidecar) are those of the rendered, lifted surface.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/renderer/occlusion_bvh.h"
#include "geoloc/renderer/texture.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/scenario_path.h"
#include "geoloc/scenes/terrain.h"

namespace geoloc::renderer {

constexpr double kTagLiftM = 0.001;               // tag surface above its down_m, metres
constexpr int kTagTexelsPerCell = 32;             // tag texture resolution, texels per code cell
constexpr double kGroundPlaneHalfSizeM = 4000.0;  // the plane spans +-this around the origin, m

// Thrown for a world that cannot be built; the message names the scenario
// file and the field ("FILE: world.tags[2].id: ...").
class WorldError : public scenes::InputError {
 public:
  using scenes::InputError::InputError;
};

// One triangle's texture mapping.
struct SurfaceTriangle {
  float uv0[2];        // texture coordinates at vertex 0
  float duv1[2];       // uv1 - uv0
  float duv2[2];       // uv2 - uv0
  float duv_dp[2][3];  // d(u, v) / d(position in nav) within the triangle's plane, 1/m
};

// One mesh of the scene (the ground, a tag, a glTF primitive): its
// triangles in nav metres, as float (what every backend draws), and what
// they are made of. A backend's geometry k is surfaces[k].
struct Surface {
  std::vector<float> positions;               // x, y, z per vertex, NED metres
  std::vector<std::uint32_t> indices;         // three vertices per triangle
  std::shared_ptr<const MipTexture> texture;  // base colour, nullptr = uniform
  Rgb factor{1.0f};                           // multiplies the texture (or is the albedo)
  int tag_index = -1;                         // index into SceneMesh::tags, -1 = not a tag
  bool casts_shadow = false;                  // can shadow others (SceneMesh::any_shadow_caster)
  std::vector<SurfaceTriangle> triangles;     // per triangle, in index order
};

struct TagInstance {
  scenes::TagSpec spec;
  int index = 0;                  // in world.tags
  int total_width_cells = 0;      // printed tag, cells across
  int width_at_border_cells = 0;  // detected quad, cells across
  Eigen::Vector3d centre_in_nav;  // rendered surface, NED m
  Eigen::Vector3d right_in_nav;   // unit, printed image's +x
  Eigen::Vector3d down_in_nav;    // unit, printed image's +y (towards its bottom edge)
  // The detected quad's corners in AprilTag's detection order (p[0..3]):
  // printed bottom-left, bottom-right, top-right, top-left.
  std::array<Eigen::Vector3d, 4> corners_in_nav;
  // The moving target whose tag this is (Scenario::TagOfTarget of a target
  // with a track), unset for a tag that stays put. The fields above are the
  // tag at the track's start; at time t it is translated by OffsetAt(t) and
  // keeps its yaw (Scenario::Check: a level track over a plane ground).
  std::optional<scenes::TargetSpec> rides;

  bool moves() const { return rides.has_value(); }
  // PositionAt(t) - the track's start, NED m; zero for a static tag.
  Eigen::Vector3d OffsetAt(double t_s) const;
  // The tag where it is at t_s: centre and corners translated.
  TagInstance At(double t_s) const;
};

struct SceneMesh {
  std::vector<Surface> surfaces;
  std::vector<TagInstance> tags;  // world.tags, in order, static ones where they stay
  // The surfaces of the tags that move (TagInstance::moves), in order. A
  // backend draws them at each frame's (or sample's) time from
  // SurfacePositionsAt and every other surface as built.
  std::vector<size_t> moving_surfaces;
  // Grey render (render.output grey): every texture holds one channel, the
  // luminance of factor * texel, and every factor is 1 (or the luminance).
  bool grey = false;
  size_t triangle_count = 0;
  // The ground's height function (scenes/terrain.h), tag pads pressed: what
  // the ground surface draws (for a glTF ground the highest surface of its
  // triangles, renderer/gltf_terrain.h).
  scenes::Terrain terrain;

  // What can cast a shadow: every surface but the plane ground and the tags
  // lying on it (flat, face up, within kTagLiftM of the ground: they can only
  // shadow what lies less than kTagLiftM above them).
  bool any_shadow_caster() const;
  // Whether any triangle meets the segment origin + t direction, t in
  // (0, t_max): the sidecar's line of sight, the same for every backend
  // (double precision, Moller-Trumbore, on the float vertices), with the
  // moving tags where they are at time_s (0: at their tracks' starts, where
  // every target waits until its start_time_s >= 0). Through
  // occlusion_index while it was built from these surfaces (the same
  // triangle count) and no tag moves, else OccludedBruteForce.
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                double time_s = 0.0) const;
  // The same over every triangle in turn: the reference the index must
  // agree with (tests/renderer/scene_mesh_test.cpp, bench/occlusion_bench.cpp).
  bool OccludedBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          double t_max, double time_s = 0.0) const;
  // Builds occlusion_index over the current surfaces (BuildSceneMesh does;
  // a mesh assembled by hand calls it once its surfaces are final).
  void BuildOcclusionIndex();
  std::shared_ptr<const OcclusionBvh> occlusion_index;

  bool any_moving_tag() const { return !moving_surfaces.empty(); }
  // Every tag where it is at t_s (TagInstance::At): the one placement that
  // the analytic truth (ProjectTag, the sidecar, the tag windows) and both
  // backends use for a frame.
  std::vector<TagInstance> TagsAt(double t_s) const;
  // Surface k's float vertices (Surface::positions' layout) at t_s: each
  // vertex translated by its tag's OffsetAt(t_s) in double precision, then
  // rounded to float; the built positions for a surface that does not move.
  // Its triangles' texture mappings do not depend on where it is.
  std::vector<float> SurfacePositionsAt(size_t k, double t_s) const;
};

// Loads every file the world names, relative to the scenario file's
// directory. Throws WorldError naming the file and the field.
SceneMesh BuildSceneMesh(const scenes::Scenario& scenario);

// Resolves a path written in a scenario file (scenes/scenario_path.h; in
// scenes so that the commands that render nothing need no renderer).
using scenes::ResolveScenarioPath;

}  // namespace geoloc::renderer
