#pragma once
// The renderable world of a scenario (`world:` block): the ground (a flat
// textured plane or a glTF terrain), AprilTag quads and extra glTF models,
// each an Embree triangle geometry of one committed Embree scene.
// Intersection is Embree's.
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
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "geoloc/renderer/embree_device.h"
#include "geoloc/renderer/texture.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario.h"

struct RTCSceneTy;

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

// What an Embree geometry is made of.
struct Surface {
  std::shared_ptr<const MipTexture> texture;  // base colour, nullptr = uniform
  Rgb factor{1.0f};                           // multiplies the texture (or is the albedo)
  int tag_index = -1;                         // index into World::tags(), -1 = not a tag
  bool casts_shadow = false;                  // part of shadow_scene()
  std::vector<SurfaceTriangle> triangles;     // by Embree primID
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
};

struct RayHit {
  bool hit = false;
  float t = 0.0f;  // ray parameter at the hit
  unsigned geom_id = 0;
  unsigned prim_id = 0;
  float u = 0.0f, v = 0.0f;                      // Embree barycentrics
  Eigen::Vector3f ng = Eigen::Vector3f::Zero();  // geometric normal, unnormalised
};

// Up to kTextureLanes primary hits in structure-of-arrays form, for
// World::GreyAlbedo.
struct HitLanes {
  unsigned geom_id[kTextureLanes];
  unsigned prim_id[kTextureLanes];
  float u[kTextureLanes];  // Embree barycentrics
  float v[kTextureLanes];
  float dpdx[3][kTextureLanes];  // footprint axes on the surface, nav metres
  float dpdy[3][kTextureLanes];
};

class World {
 public:
  // Loads every file the world names, relative to the scenario file's
  // directory. Throws WorldError naming the file and the field.
  World(const EmbreeDevice& device, const scenes::Scenario& scenario);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  RTCSceneTy* scene() const { return scene_; }
  // What can cast a shadow: every geometry but the plane ground and the tags
  // lying on it (flat, face up, within kTagLiftM of the ground: they can only
  // shadow what lies less than kTagLiftM above them). nullptr when nothing
  // can; then no shadow ray is needed.
  RTCSceneTy* shadow_scene() const { return shadow_scene_; }
  // Axis-aligned bounds of shadow_scene(), NED metres (empty when none).
  const Eigen::Vector3f& shadow_lower() const { return shadow_lower_; }
  const Eigen::Vector3f& shadow_upper() const { return shadow_upper_; }
  // Grey render (render.output grey): every texture holds one channel, the
  // luminance of factor * texel, and every factor is 1 (or the luminance).
  bool grey() const { return grey_; }
  const Surface& surface(unsigned geom_id) const { return surfaces_[geom_id]; }
  const std::vector<TagInstance>& tags() const { return tags_; }
  size_t triangle_count() const { return triangle_count_; }

  // One ray (not the fast path; for tests and the sidecar's visibility).
  RayHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  // Whether anything lies on the segment origin + t direction, t in (0, t_max).
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double t_max) const;

  // Albedo at a hit for a footprint (dP/dx, dP/dy in nav metres).
  Rgb Albedo(const RayHit& hit, const float dpdx[3], const float dpdy[3]) const;
  // Grey worlds: Albedo(...).r of the lanes whose bit is set in `lanes`,
  // filtered a packet at a time (one MipTexture::SampleGrey per texture among
  // them). Other lanes of `albedo` are left alone.
  void GreyAlbedo(const HitLanes& hits, unsigned lanes, float* albedo,
                  TextureKernel kernel = TextureKernel::kAuto) const;

 private:
  void Build(const scenes::Scenario& scenario);
  void Release();
  void AddMesh(const std::vector<Eigen::Vector3d>& positions,
               const std::vector<Eigen::Vector2f>& uvs, const std::vector<std::uint32_t>& indices,
               std::shared_ptr<const MipTexture> texture, Rgb factor, int tag_index,
               bool casts_shadow);

  const EmbreeDevice& device_;
  RTCSceneTy* scene_ = nullptr;
  RTCSceneTy* shadow_scene_ = nullptr;
  int shadow_geometries_ = 0;
  Eigen::Vector3f shadow_lower_ = Eigen::Vector3f::Constant(INFINITY);
  Eigen::Vector3f shadow_upper_ = Eigen::Vector3f::Constant(-INFINITY);
  bool grey_ = false;
  std::vector<Surface> surfaces_;
  std::vector<TagInstance> tags_;
  size_t triangle_count_ = 0;
};

// Resolves a path written in a scenario file: relative paths are taken from
// the scenario file's directory (the working directory for a scenario built
// in code).
std::string ResolveScenarioPath(const scenes::Scenario& scenario, const std::string& path);

}  // namespace geoloc::renderer
