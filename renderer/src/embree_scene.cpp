#include "geoloc/renderer/embree_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

namespace geoloc::renderer {
namespace {

RTCGeometry NewTriangles(RTCDevice device, const Surface& s,
                         const std::vector<float>* positions = nullptr) {
  const std::vector<float>& p = positions ? *positions : s.positions;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const size_t vertices = p.size() / 3;
  float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices));
  std::copy(p.begin(), p.end(), vb);
  const size_t faces = s.indices.size() / 3;
  unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), faces));
  std::copy(s.indices.begin(), s.indices.end(), ib);
  rtcCommitGeometry(geom);
  return geom;
}

}  // namespace

EmbreeScene::EmbreeScene(const EmbreeDevice& device, std::shared_ptr<const SceneMesh> mesh)
    : device_(device), mesh_(std::move(mesh)) {
  // A constructor that throws runs no destructor: release what Build made.
  try {
    Build();
  } catch (...) {
    Release();
    throw;
  }
}

void EmbreeScene::Build() {
  const auto fail = [](const std::string& message) { throw WorldError("world: " + message); };
  scene_ = rtcNewScene(device_.get());
  if (!scene_) fail("cannot create the Embree scene");
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  shadow_scene_ = rtcNewScene(device_.get());
  if (!shadow_scene_) fail("cannot create the Embree scene");
  rtcSetSceneBuildQuality(shadow_scene_, RTC_BUILD_QUALITY_HIGH);
  int shadow_geometries = 0;
  const std::vector<size_t>& moving = mesh_->moving_surfaces;
  for (size_t k = 0; k < mesh_->surfaces.size(); ++k) {
    const Surface& s = mesh_->surfaces[k];
    // A moving tag's surface keeps its ID free here: EmbreeMovingTags
    // attaches it under the same ID each frame.
    if (std::find(moving.begin(), moving.end(), k) != moving.end()) continue;
    RTCGeometry geom = NewTriangles(device_.get(), s);
    rtcAttachGeometryByID(scene_, geom, static_cast<unsigned>(k));
    rtcReleaseGeometry(geom);
    if (s.casts_shadow) {
      RTCGeometry shadow = NewTriangles(device_.get(), s);
      rtcAttachGeometry(shadow_scene_, shadow);
      rtcReleaseGeometry(shadow);
      ++shadow_geometries;
    }
  }
  rtcCommitScene(scene_);
  rtcCommitScene(shadow_scene_);
  if (shadow_geometries == 0) {
    rtcReleaseScene(shadow_scene_);
    shadow_scene_ = nullptr;
  } else {
    RTCBounds b;
    rtcGetSceneBounds(shadow_scene_, &b);
    shadow_lower_ = Eigen::Vector3f(b.lower_x, b.lower_y, b.lower_z);
    shadow_upper_ = Eigen::Vector3f(b.upper_x, b.upper_y, b.upper_z);
  }
  if (rtcGetDeviceError(device_.get()) != RTC_ERROR_NONE) fail("Embree could not build the scene");
}

EmbreeScene::~EmbreeScene() { Release(); }

EmbreeMovingTags::EmbreeMovingTags(const EmbreeScene& world, double t_s) {
  const SceneMesh& mesh = world.mesh();
  if (!mesh.any_moving_tag()) return;
  RTCDevice device = world.device().get();
  scene_ = rtcNewScene(device);
  if (!scene_) throw WorldError("world: cannot create the Embree scene of the moving tags");
  // As the static scene's (EmbreeScene::Build), so that a moving tag is
  // traced as a static one is.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  for (const size_t k : mesh.moving_surfaces) {
    const std::vector<float> positions = mesh.SurfacePositionsAt(k, t_s);
    RTCGeometry geom = NewTriangles(device, mesh.surfaces[k], &positions);
    rtcAttachGeometryByID(scene_, geom, static_cast<unsigned>(k));
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(scene_);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    rtcReleaseScene(scene_);
    scene_ = nullptr;
    throw WorldError("world: Embree could not build the scene of the moving tags");
  }
}

EmbreeMovingTags::~EmbreeMovingTags() {
  if (scene_) rtcReleaseScene(scene_);
}

void EmbreeScene::Release() {
  if (shadow_scene_) rtcReleaseScene(shadow_scene_);
  if (scene_) rtcReleaseScene(scene_);
  shadow_scene_ = nullptr;
  scene_ = nullptr;
}

RayHit EmbreeScene::Intersect(const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  RayHit hit;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  hit.hit = true;
  hit.t = rh.ray.tfar;
  hit.geom_id = rh.hit.geomID;
  hit.prim_id = rh.hit.primID;
  hit.u = rh.hit.u;
  hit.v = rh.hit.v;
  hit.ng = Eigen::Vector3f(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  return hit;
}

bool EmbreeScene::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                           double t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  ray.org_x = static_cast<float>(origin.x());
  ray.org_y = static_cast<float>(origin.y());
  ray.org_z = static_cast<float>(origin.z());
  ray.dir_x = static_cast<float>(direction.x());
  ray.dir_y = static_cast<float>(direction.y());
  ray.dir_z = static_cast<float>(direction.z());
  ray.tnear = 0.0f;
  ray.tfar = static_cast<float>(t_max);
  ray.mask = 0xFFFFFFFFu;
  rtcOccluded1(scene_, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

Rgb EmbreeScene::Albedo(const RayHit& hit, const float dpdx[3], const float dpdy[3]) const {
  const Surface& s = mesh_->surfaces[hit.geom_id];
  if (!s.texture) return s.factor;
  const SurfaceTriangle& tri = s.triangles[hit.prim_id];
  const float u = tri.uv0[0] + hit.u * tri.duv1[0] + hit.v * tri.duv2[0];
  const float v = tri.uv0[1] + hit.u * tri.duv1[1] + hit.v * tri.duv2[1];
  const auto d = [&](int r, const float* dp) {
    return tri.duv_dp[r][0] * dp[0] + tri.duv_dp[r][1] * dp[1] + tri.duv_dp[r][2] * dp[2];
  };
  return s.texture->Sample(u, v, d(0, dpdx), d(1, dpdx), d(0, dpdy), d(1, dpdy)) * s.factor;
}

namespace {

// Hit lane `lane` on triangle `tri` as texture lane `slot`: its texture
// coordinates and footprint axes (EmbreeScene::Albedo's mapping).
inline void ToTextureLane(const SurfaceTriangle& tri, const HitLanes& hits, int lane,
                          TextureLanes& packet, int slot) {
  const auto d = [&](int r, const float(*dp)[kTextureLanes]) {
    return tri.duv_dp[r][0] * dp[0][lane] + tri.duv_dp[r][1] * dp[1][lane] +
           tri.duv_dp[r][2] * dp[2][lane];
  };
  packet.u[slot] = tri.uv0[0] + hits.u[lane] * tri.duv1[0] + hits.v[lane] * tri.duv2[0];
  packet.v[slot] = tri.uv0[1] + hits.u[lane] * tri.duv1[1] + hits.v[lane] * tri.duv2[1];
  packet.dudx[slot] = d(0, hits.dpdx);
  packet.dvdx[slot] = d(1, hits.dpdx);
  packet.dudy[slot] = d(0, hits.dpdy);
  packet.dvdy[slot] = d(1, hits.dpdy);
}

}  // namespace

void EmbreeScene::GreyAlbedo(const HitLanes& hits, unsigned lanes, float* albedo,
                             TextureKernel kernel) const {
  if (!mesh_->grey) throw std::logic_error("EmbreeScene::GreyAlbedo: the world is not grey");
  constexpr unsigned kAll = (1u << kTextureLanes) - 1;
  while (lanes != 0) {
    // The lanes on the same geometry as the first one left.
    const unsigned geom = hits.geom_id[__builtin_ctz(lanes)];
    unsigned same = 0;
    for (int l = 0; l < kTextureLanes; ++l) {
      if ((lanes >> l & 1u) && hits.geom_id[l] == geom) same |= 1u << l;
    }
    lanes &= ~same;
    const Surface& s = mesh_->surfaces[geom];
    if (!s.texture) {
      for (int l = 0; l < kTextureLanes; ++l) {
        if (same >> l & 1u) albedo[l] = s.factor.r;
      }
      continue;
    }
    TextureLanes packet;
    alignas(64) float out[kTextureLanes];
    int lane_of[kTextureLanes];
    int n = 0;
    bool one_triangle = same == kAll;
    for (int l = 1; l < kTextureLanes && one_triangle; ++l) {
      one_triangle = hits.prim_id[l] == hits.prim_id[0];
    }
    if (one_triangle) {
      // Every lane on one triangle (adjacent pixels on a large quad): lane l
      // is texture lane l, with the triangle looked up once.
      const SurfaceTriangle& tri = s.triangles[hits.prim_id[0]];
      for (int l = 0; l < kTextureLanes; ++l) {
        ToTextureLane(tri, hits, l, packet, l);
        lane_of[n++] = l;
      }
    } else {
      for (int l = 0; l < kTextureLanes; ++l) {
        if (!(same >> l & 1u)) continue;
        ToTextureLane(s.triangles[hits.prim_id[l]], hits, l, packet, n);
        lane_of[n++] = l;
      }
      for (int k = n; k < kTextureLanes; ++k) {  // unused lanes repeat the first
        packet.u[k] = packet.u[0];
        packet.v[k] = packet.v[0];
        packet.dudx[k] = packet.dudx[0];
        packet.dvdx[k] = packet.dvdx[0];
        packet.dudy[k] = packet.dudy[0];
        packet.dvdy[k] = packet.dvdy[0];
      }
    }
    s.texture->SampleGrey(packet, out, kernel);
    for (int k = 0; k < n; ++k) albedo[lane_of[k]] = out[k] * s.factor.r;
  }
}

}  // namespace geoloc::renderer
