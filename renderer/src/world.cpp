#include "geoloc/renderer/world.h"

#include <embree3/rtcore.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <limits>

#include "geoloc/renderer/apriltag_family.h"
#include "geoloc/renderer/gltf_model.h"

namespace geoloc::renderer {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kGroundTiles = 64;  // the plane is kGroundTiles^2 quads (keeps Embree's floats local)

std::string SourceOf(const scenes::Scenario& s) {
  return s.source_path.empty() ? std::string("<scenario>") : s.source_path;
}

// Rotation about down by yaw (clockwise from north seen from above).
Eigen::Matrix3d YawRotation(double yaw_deg) {
  const double a = yaw_deg * kPi / 180.0;
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return r;
}

SurfaceTriangle MakeTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                             const Eigen::Vector3d& p2, const Eigen::Vector2f& t0,
                             const Eigen::Vector2f& t1, const Eigen::Vector2f& t2) {
  SurfaceTriangle tri{};
  const Eigen::Vector2d uv0 = t0.cast<double>();
  const Eigen::Vector2d duv1 = (t1 - t0).cast<double>();
  const Eigen::Vector2d duv2 = (t2 - t0).cast<double>();
  tri.uv0[0] = t0.x();
  tri.uv0[1] = t0.y();
  tri.duv1[0] = static_cast<float>(duv1.x());
  tri.duv1[1] = static_cast<float>(duv1.y());
  tri.duv2[0] = static_cast<float>(duv2.x());
  tri.duv2[1] = static_cast<float>(duv2.y());
  // dP in the plane = a e1 + b e2; (a, b) = G^-1 [e1 e2]^T dP; duv = a duv1 + b duv2.
  const Eigen::Vector3d e1 = p1 - p0;
  const Eigen::Vector3d e2 = p2 - p0;
  Eigen::Matrix2d g;
  g << e1.dot(e1), e1.dot(e2), e1.dot(e2), e2.dot(e2);
  const double det = g.determinant();
  if (!(std::abs(det) > 1e-18 * (e1.squaredNorm() * e2.squaredNorm() + 1e-300))) return tri;
  Eigen::Matrix<double, 2, 3> e;
  e.row(0) = e1.transpose();
  e.row(1) = e2.transpose();
  Eigen::Matrix2d duv;
  duv.col(0) = duv1;
  duv.col(1) = duv2;
  const Eigen::Matrix<double, 2, 3> m = duv * g.inverse() * e;
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) tri.duv_dp[r][c] = static_cast<float>(m(r, c));
  }
  (void)uv0;
  return tri;
}

std::shared_ptr<const MipTexture> TagTexture(const AprilTagFamily& family, int id,
                                             const scenes::TagSpec& spec) {
  const std::vector<std::uint8_t> print = family.Render(id, kTagTexelsPerCell);
  const int side = family.total_width() * kTagTexelsPerCell;
  std::vector<float> texels(print.size());  // grey print: one channel
  for (size_t i = 0; i < print.size(); ++i) {
    texels[i] = static_cast<float>(print[i] ? spec.white_albedo : spec.black_albedo);
  }
  return std::make_shared<MipTexture>(side, side, std::move(texels), TextureWrap::kClamp);
}

}  // namespace

std::string ResolveScenarioPath(const scenes::Scenario& scenario, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || scenario.source_path.empty()) return p.lexically_normal().string();
  return (std::filesystem::path(scenario.source_path).parent_path() / p)
      .lexically_normal()
      .string();
}

World::World(const EmbreeDevice& device, const scenes::Scenario& scenario) : device_(device) {
  // A constructor that throws runs no destructor: release what Build made.
  try {
    Build(scenario);
  } catch (...) {
    Release();
    throw;
  }
}

void World::Build(const scenes::Scenario& scenario) {
  const std::string source = SourceOf(scenario);
  const auto fail = [&](const std::string& field, const std::string& message) {
    throw WorldError(source + ": " + field + ": " + message);
  };
  scene_ = rtcNewScene(device_.get());
  if (!scene_) fail("world", "cannot create the Embree scene");
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  shadow_scene_ = rtcNewScene(device_.get());
  if (!shadow_scene_) fail("world", "cannot create the Embree scene");
  rtcSetSceneBuildQuality(shadow_scene_, RTC_BUILD_QUALITY_HIGH);
  grey_ = scenario.render.output == scenes::RenderOutput::kGrey;

  const scenes::WorldSpec& w = scenario.world;
  // Ground.
  if (w.ground.kind == scenes::GroundKind::kPlane) {
    std::shared_ptr<const MipTexture> texture;
    if (!w.ground.texture.empty()) {
      try {
        texture = std::make_shared<MipTexture>(
            LoadTexture(ResolveScenarioPath(scenario, w.ground.texture), TextureWrap::kRepeat));
      } catch (const std::exception& e) {
        fail("world.ground.texture", e.what());
      }
    }
    // u along east, v along south: the texture reads upright on a north-up map.
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Vector2f> uvs;
    std::vector<std::uint32_t> indices;
    const double step = 2.0 * kGroundPlaneHalfSizeM / kGroundTiles;
    const double size = w.ground.texture_size_m;
    for (int i = 0; i <= kGroundTiles; ++i) {
      for (int j = 0; j <= kGroundTiles; ++j) {
        const double north = -kGroundPlaneHalfSizeM + i * step;
        const double east = -kGroundPlaneHalfSizeM + j * step;
        positions.emplace_back(north, east, w.ground.down_m);
        uvs.emplace_back(static_cast<float>(east / size), static_cast<float>(-north / size));
      }
    }
    for (int i = 0; i < kGroundTiles; ++i) {
      for (int j = 0; j < kGroundTiles; ++j) {
        const std::uint32_t a = i * (kGroundTiles + 1) + j;
        const std::uint32_t b = a + 1;
        const std::uint32_t c = a + kGroundTiles + 1;
        const std::uint32_t d = c + 1;
        indices.insert(indices.end(), {a, b, d, a, d, c});
      }
    }
    AddMesh(positions, uvs, indices, texture, Rgb(static_cast<float>(w.ground.albedo)), -1, false);
  } else {
    GltfModel terrain;
    try {
      terrain = LoadGltf(ResolveScenarioPath(scenario, w.ground.gltf));
    } catch (const std::exception& e) {
      fail("world.ground.gltf", e.what());
    }
    for (const GltfPrimitive& p : terrain.primitives) {
      AddMesh(p.positions, p.uvs, p.indices, p.texture >= 0 ? terrain.textures[p.texture] : nullptr,
              p.base_color, -1, true);
    }
  }

  // Tags.
  for (size_t i = 0; i < w.tags.size(); ++i) {
    const scenes::TagSpec& spec = w.tags[i];
    const std::string at = "world.tags[" + std::to_string(i) + "]";
    std::unique_ptr<AprilTagFamily> family;
    try {
      family = std::make_unique<AprilTagFamily>(spec.family);
    } catch (const std::exception& e) {
      fail(at + ".family", e.what());
    }
    if (spec.id < 0 || spec.id >= family->code_count()) {
      fail(at + ".id", "id " + std::to_string(spec.id) + " is outside " + spec.family + ", whose " +
                           std::to_string(family->code_count()) + " codes are ids 0.." +
                           std::to_string(family->code_count() - 1));
    }
    if (!(spec.size_m > 0.0)) fail(at + ".size_m", "must be > 0");
    TagInstance tag;
    tag.spec = spec;
    tag.index = static_cast<int>(i);
    tag.total_width_cells = family->total_width();
    tag.width_at_border_cells = family->width_at_border();
    const Eigen::Matrix3d yaw = YawRotation(spec.yaw_deg);
    tag.right_in_nav = yaw * Eigen::Vector3d(0, 1, 0);  // east at yaw 0
    tag.down_in_nav = yaw * Eigen::Vector3d(-1, 0, 0);  // south at yaw 0
    tag.centre_in_nav = spec.p_in_nav - Eigen::Vector3d(0, 0, kTagLiftM);
    const double half_quad = 0.5 * spec.size_m;
    const int tcx[4] = {-1, 1, 1, -1};  // AprilTag's order: (-1, 1), (1, 1), (1, -1), (-1, -1)
    const int tcy[4] = {1, 1, -1, -1};
    for (int k = 0; k < 4; ++k) {
      tag.corners_in_nav[k] =
          tag.centre_in_nav + half_quad * (tcx[k] * tag.right_in_nav + tcy[k] * tag.down_in_nav);
    }
    const double half_print = half_quad * tag.total_width_cells / tag.width_at_border_cells;
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Vector2f> uvs;
    for (int k = 0; k < 4; ++k) {
      const double sx = (k == 1 || k == 2) ? 1.0 : -1.0;  // 0 top-left, 1 top-right, ...
      const double sy = k < 2 ? -1.0 : 1.0;
      positions.push_back(tag.centre_in_nav +
                          half_print * (sx * tag.right_in_nav + sy * tag.down_in_nav));
      uvs.emplace_back(static_cast<float>(0.5 * (sx + 1)), static_cast<float>(0.5 * (sy + 1)));
    }
    // On the plane ground a tag casts no shadow (see World::shadow_scene).
    const bool on_ground = w.ground.kind == scenes::GroundKind::kPlane &&
                           std::abs(spec.p_in_nav.z() - w.ground.down_m) <= 1e-6;
    AddMesh(positions, uvs, {0, 1, 2, 0, 2, 3}, TagTexture(*family, spec.id, spec), Rgb(1.0f),
            static_cast<int>(i), !on_ground);
    tags_.push_back(tag);
  }

  // Models.
  for (size_t i = 0; i < w.models.size(); ++i) {
    const scenes::ModelSpec& spec = w.models[i];
    GltfModel model;
    try {
      model = LoadGltf(ResolveScenarioPath(scenario, spec.gltf));
    } catch (const std::exception& e) {
      fail("world.models[" + std::to_string(i) + "].gltf", e.what());
    }
    const Eigen::Matrix3d yaw = YawRotation(spec.yaw_deg);
    for (GltfPrimitive& p : model.primitives) {
      for (Eigen::Vector3d& v : p.positions) v = spec.p_in_nav + yaw * (spec.scale * v);
      AddMesh(p.positions, p.uvs, p.indices, p.texture >= 0 ? model.textures[p.texture] : nullptr,
              p.base_color, -1, true);
    }
  }

  rtcCommitScene(scene_);
  rtcCommitScene(shadow_scene_);
  if (shadow_geometries_ == 0) {
    rtcReleaseScene(shadow_scene_);
    shadow_scene_ = nullptr;
  } else {
    RTCBounds b;
    rtcGetSceneBounds(shadow_scene_, &b);
    shadow_lower_ = Eigen::Vector3f(b.lower_x, b.lower_y, b.lower_z);
    shadow_upper_ = Eigen::Vector3f(b.upper_x, b.upper_y, b.upper_z);
  }
  const RTCError error = rtcGetDeviceError(device_.get());
  if (error != RTC_ERROR_NONE) fail("world", "Embree could not build the scene");
}

World::~World() { Release(); }

void World::Release() {
  if (shadow_scene_) rtcReleaseScene(shadow_scene_);
  if (scene_) rtcReleaseScene(scene_);
  shadow_scene_ = nullptr;
  scene_ = nullptr;
}

namespace {

RTCGeometry NewTriangles(RTCDevice device, const std::vector<Eigen::Vector3d>& positions,
                         const std::vector<std::uint32_t>& indices) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  float* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
  for (size_t i = 0; i < positions.size(); ++i) {
    for (int c = 0; c < 3; ++c) vb[3 * i + c] = static_cast<float>(positions[i][c]);
  }
  const size_t faces = indices.size() / 3;
  unsigned* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), faces));
  for (size_t i = 0; i < 3 * faces; ++i) ib[i] = indices[i];
  rtcCommitGeometry(geom);
  return geom;
}

}  // namespace

void World::AddMesh(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<Eigen::Vector2f>& uvs,
                    const std::vector<std::uint32_t>& indices,
                    std::shared_ptr<const MipTexture> texture, Rgb factor, int tag_index,
                    bool casts_shadow) {
  const size_t faces = indices.size() / 3;
  Surface surface;
  if (grey_) {  // fold the factor into one-channel texels (or a grey factor)
    if (texture &&
        (texture->channels() != 1 || factor.r != 1.0f || factor.g != 1.0f || factor.b != 1.0f)) {
      texture = std::make_shared<MipTexture>(texture->GreyScaled(factor));
      factor = Rgb(1.0f);
    } else if (!texture) {
      factor = Rgb(factor.Luminance());
    }
  }
  surface.texture = std::move(texture);
  surface.factor = factor;
  surface.tag_index = tag_index;
  surface.casts_shadow = casts_shadow;
  surface.triangles.reserve(faces);
  for (size_t f = 0; f < faces; ++f) {
    const std::uint32_t a = indices[3 * f], b = indices[3 * f + 1], c = indices[3 * f + 2];
    surface.triangles.push_back(
        MakeTriangle(positions[a], positions[b], positions[c], uvs[a], uvs[b], uvs[c]));
  }
  RTCGeometry geom = NewTriangles(device_.get(), positions, indices);
  const unsigned id = rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  if (casts_shadow) {
    RTCGeometry shadow = NewTriangles(device_.get(), positions, indices);
    rtcAttachGeometry(shadow_scene_, shadow);
    rtcReleaseGeometry(shadow);
    ++shadow_geometries_;
  }
  if (surfaces_.size() <= id) surfaces_.resize(id + 1);
  surfaces_[id] = std::move(surface);
  triangle_count_ += faces;
}

RayHit World::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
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

bool World::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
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

Rgb World::Albedo(const RayHit& hit, const float dpdx[3], const float dpdy[3]) const {
  const Surface& s = surfaces_[hit.geom_id];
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
// coordinates and footprint axes (World::Albedo's mapping).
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

void World::GreyAlbedo(const HitLanes& hits, unsigned lanes, float* albedo,
                       TextureKernel kernel) const {
  if (!grey_) throw std::logic_error("World::GreyAlbedo: the world is not grey");
  constexpr unsigned kAll = (1u << kTextureLanes) - 1;
  while (lanes != 0) {
    // The lanes on the same geometry as the first one left.
    const unsigned geom = hits.geom_id[__builtin_ctz(lanes)];
    unsigned same = 0;
    for (int l = 0; l < kTextureLanes; ++l) {
      if ((lanes >> l & 1u) && hits.geom_id[l] == geom) same |= 1u << l;
    }
    lanes &= ~same;
    const Surface& s = surfaces_[geom];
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
