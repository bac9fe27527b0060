#pragma once
// The Embree backend's scene: a SceneMesh (scene_mesh.h) as one committed
// Embree scene of triangle geometries (geometry k = surface k), a second
// one of the shadow casters, and the texture lookups at Embree's hits.
// Intersection is Embree's. The tags that move are not in it: each frame
// (each sample time with motion blur) puts them in a small scene of its own
// (EmbreeMovingTags), traced after this one with the nearer hit winning, so
// the static BVH is built once and shared by concurrent frames untouched.
#include <Eigen/Core>
#include <cmath>
#include <memory>

#include "geoloc/renderer/embree_device.h"
#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/renderer/texture.h"

struct RTCSceneTy;

namespace geoloc::renderer {

struct RayHit {
  bool hit = false;
  float t = 0.0f;  // ray parameter at the hit
  unsigned geom_id = 0;
  unsigned prim_id = 0;
  float u = 0.0f, v = 0.0f;                      // Embree barycentrics
  Eigen::Vector3f ng = Eigen::Vector3f::Zero();  // geometric normal, unnormalised
};

// Up to kTextureLanes primary hits in structure-of-arrays form, for
// EmbreeScene::GreyAlbedo.
struct HitLanes {
  unsigned geom_id[kTextureLanes];
  unsigned prim_id[kTextureLanes];
  float u[kTextureLanes];  // Embree barycentrics
  float v[kTextureLanes];
  float dpdx[3][kTextureLanes];  // footprint axes on the surface, nav metres
  float dpdy[3][kTextureLanes];
};

class EmbreeScene {
 public:
  // Embree's BVH of every surface of `mesh` (geometry k = mesh->surfaces[k])
  // and of the shadow casters. Throws WorldError when Embree cannot build it.
  EmbreeScene(const EmbreeDevice& device, std::shared_ptr<const SceneMesh> mesh);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  const SceneMesh& mesh() const { return *mesh_; }
  const EmbreeDevice& device() const { return device_; }

  // Every surface but the moving tags (SceneMesh::moving_surfaces).
  RTCSceneTy* scene() const { return scene_; }
  // What can cast a shadow: every geometry but the plane ground and the tags
  // lying on it (flat, face up, within kTagLiftM of the ground: they can only
  // shadow what lies less than kTagLiftM above them). nullptr when nothing
  // can; then no shadow ray is needed.
  RTCSceneTy* shadow_scene() const { return shadow_scene_; }
  // Axis-aligned bounds of shadow_scene(), NED metres (empty when none).
  const Eigen::Vector3f& shadow_lower() const { return shadow_lower_; }
  const Eigen::Vector3f& shadow_upper() const { return shadow_upper_; }
  // SceneMesh::grey.
  bool grey() const { return mesh_->grey; }
  const Surface& surface(unsigned geom_id) const { return mesh_->surfaces[geom_id]; }

  // One ray (not the fast path; for tests) against scene(): the moving tags
  // are not seen.
  RayHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  // Whether anything of scene() lies on the segment origin + t direction,
  // t in (0, t_max).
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
  void Build();
  void Release();

  const EmbreeDevice& device_;
  std::shared_ptr<const SceneMesh> mesh_;
  RTCSceneTy* scene_ = nullptr;
  RTCSceneTy* shadow_scene_ = nullptr;
  Eigen::Vector3f shadow_lower_ = Eigen::Vector3f::Constant(INFINITY);
  Eigen::Vector3f shadow_upper_ = Eigen::Vector3f::Constant(-INFINITY);
};

// The moving tags at one time: their quads where SceneMesh::SurfacePositionsAt
// puts them, as one committed Embree scene whose geometry IDs are their
// surface indices (so a hit reads its texture, triangle and tag index as a
// hit in EmbreeScene::scene() does). Made per frame by whoever renders it;
// tracing both scenes into one ray hit keeps the nearer (Embree writes a hit
// only when it is nearer than the ray's tfar). The moving tags lie on the
// plane ground (BuildSceneMesh refuses others) and cast no shadow, so they
// need no shadow scene. scene() is nullptr when no tag moves.
class EmbreeMovingTags {
 public:
  EmbreeMovingTags(const EmbreeScene& world, double t_s);
  ~EmbreeMovingTags();
  EmbreeMovingTags(const EmbreeMovingTags&) = delete;
  EmbreeMovingTags& operator=(const EmbreeMovingTags&) = delete;

  RTCSceneTy* scene() const { return scene_; }

 private:
  RTCSceneTy* scene_ = nullptr;
};

}  // namespace geoloc::renderer
