#include "geoloc/renderer/scene_mesh.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "geoloc/renderer/apriltag_family.h"
#include "geoloc/renderer/gltf_model.h"
#include "geoloc/renderer/gltf_terrain.h"
#include "geoloc/scenes/heightmap_reader.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/tag_geometry.h"
#include "segment_triangle.h"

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

void AddMesh(SceneMesh& mesh, const std::vector<Eigen::Vector3d>& positions,
             const std::vector<Eigen::Vector2f>& uvs, const std::vector<std::uint32_t>& indices,
             std::shared_ptr<const MipTexture> texture, Rgb factor, int tag_index,
             bool casts_shadow);

}  // namespace

SceneMesh BuildSceneMesh(const scenes::Scenario& scenario) {
  SceneMesh mesh;
  const std::string source = SourceOf(scenario);
  const auto fail = [&](const std::string& field, const std::string& message) {
    throw WorldError(source + ": " + field + ": " + message);
  };
  mesh.grey = scenario.render.output == scenes::RenderOutput::kGrey;

  const scenes::WorldSpec& w = scenario.world;
  // Ground: every kind but glTF is the terrain function (scenes/terrain.h)
  // on a grid; a heightmap's own grid, the planes a kGroundTiles^2 grid. A
  // glTF ground is drawn as its triangles, and its terrain is their highest
  // surface (gltf_terrain.h), from the same loaded model.
  if (w.ground.kind != scenes::GroundKind::kGltf) {
    try {
      mesh.terrain = scenes::LoadTerrain(scenario);
    } catch (const std::exception& e) {
      throw WorldError(e.what());
    }
    std::shared_ptr<const MipTexture> texture;
    if (!w.ground.texture.empty()) {
      try {
        texture = std::make_shared<MipTexture>(
            LoadTexture(ResolveScenarioPath(scenario, w.ground.texture), TextureWrap::kRepeat));
      } catch (const std::exception& e) {
        fail("world.ground.texture", e.what());
      }
    }
    // Vertex (i, j) at north(i), east(j); i runs south on a heightmap (its
    // rows), north on the planes.
    const bool map = w.ground.kind == scenes::GroundKind::kHeightmap;
    const scenes::HeightGrid& grid = mesh.terrain.grid();
    const int rows = map ? grid.rows : kGroundTiles + 1;
    const int cols = map ? grid.cols : kGroundTiles + 1;
    const double step = 2.0 * kGroundPlaneHalfSizeM / kGroundTiles;
    // u along east, v along south: the texture reads upright on a north-up map.
    std::vector<Eigen::Vector3d> positions;
    std::vector<Eigen::Vector2f> uvs;
    std::vector<std::uint32_t> indices;
    positions.reserve(static_cast<size_t>(rows) * cols);
    uvs.reserve(static_cast<size_t>(rows) * cols);
    const double size = w.ground.texture_size_m;
    for (int i = 0; i < rows; ++i) {
      for (int j = 0; j < cols; ++j) {
        const double north = map ? grid.NorthOf(i) : -kGroundPlaneHalfSizeM + i * step;
        const double east = map ? grid.EastOf(j) : -kGroundPlaneHalfSizeM + j * step;
        const double down = map ? grid.Down(i, j) : mesh.terrain.DownAt(north, east);
        positions.emplace_back(north, east, down);
        uvs.emplace_back(static_cast<float>(east / size), static_cast<float>(-north / size));
      }
    }
    indices.reserve(6 * static_cast<size_t>(rows - 1) * (cols - 1));
    for (int i = 0; i + 1 < rows; ++i) {
      for (int j = 0; j + 1 < cols; ++j) {
        const std::uint32_t a = i * cols + j;
        const std::uint32_t b = a + 1;
        const std::uint32_t c = a + cols;
        const std::uint32_t d = c + 1;
        // Both split on the diagonal a-d (Terrain::DownAt's), wound face up.
        if (map) {
          indices.insert(indices.end(), {a, d, b, a, c, d});
        } else {
          indices.insert(indices.end(), {a, b, d, a, d, c});
        }
      }
    }
    // The flat plane cannot shadow anything above it; a tilted plane (a sun
    // behind the slope) or a heightmap can.
    AddMesh(mesh, positions, uvs, indices, texture, Rgb(static_cast<float>(w.ground.albedo)), -1,
            w.ground.kind != scenes::GroundKind::kPlane);
  } else {
    GltfModel terrain;
    const std::string path = ResolveScenarioPath(scenario, w.ground.gltf);
    try {
      terrain = LoadGltf(path);
    } catch (const std::exception& e) {
      fail("world.ground.gltf", e.what());
    }
    try {
      mesh.terrain = GltfTerrain(terrain, scenario, path);
    } catch (const std::exception& e) {
      throw WorldError(e.what());
    }
    for (const GltfPrimitive& p : terrain.primitives) {
      AddMesh(mesh, p.positions, p.uvs, p.indices,
              p.texture >= 0 ? terrain.textures[p.texture] : nullptr, p.base_color, -1, true);
    }
  }

  // Tags. Those of moving targets ride their tracks (TagInstance::rides).
  const std::vector<const scenes::TargetSpec*> targets = scenario.AllTargets();
  std::vector<const scenes::TargetSpec*> rider(w.tags.size(), nullptr);
  for (size_t i = 0; i < targets.size(); ++i) {
    const int k = scenario.TagOfTarget(i);
    if (k >= 0 && targets[i]->moves()) rider[static_cast<size_t>(k)] = targets[i];
  }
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
    const scenes::TagAxes axes = scenes::TagAxesInNav(spec.yaw_deg);
    tag.right_in_nav = axes.right_in_nav;  // east at yaw 0
    tag.down_in_nav = axes.down_in_nav;    // south at yaw 0
    tag.centre_in_nav = spec.p_in_nav - Eigen::Vector3d(0, 0, kTagLiftM);
    tag.corners_in_nav = scenes::TagCorners(spec, tag.centre_in_nav);
    const double half_quad = 0.5 * spec.size_m;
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
    // On the plane ground a tag casts no shadow (see SceneMesh::any_shadow_caster).
    const bool on_ground = w.ground.kind == scenes::GroundKind::kPlane &&
                           std::abs(spec.p_in_nav.z() - w.ground.down_m) <= 1e-6;
    if (rider[i]) {
      // A tag on the ground casts no shadow, so the backends' shadow
      // structures (Embree's shadow scene, OSMesa's shadow map), built once,
      // hold true at every frame while the tag moves.
      if (!on_ground) {
        fail(at + ".down_m", "the tag of the moving target \"" + rider[i]->name +
                                 "\" lies off the plane ground (down_m " +
                                 scenes::MessageNumber(spec.p_in_nav.z(), 6) + ", the ground's " +
                                 scenes::MessageNumber(w.ground.down_m, 6) +
                                 "): the renderers draw a moving tag flat on the ground only, "
                                 "where it casts no shadow; give the tag and the track the "
                                 "ground's down_m");
      }
      tag.rides = *rider[i];
      mesh.moving_surfaces.push_back(mesh.surfaces.size());
    }
    AddMesh(mesh, positions, uvs, {0, 1, 2, 0, 2, 3}, TagTexture(*family, spec.id, spec), Rgb(1.0f),
            static_cast<int>(i), !on_ground);
    mesh.tags.push_back(tag);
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
      AddMesh(mesh, p.positions, p.uvs, p.indices,
              p.texture >= 0 ? model.textures[p.texture] : nullptr, p.base_color, -1, true);
    }
  }

  mesh.BuildOcclusionIndex();
  return mesh;
}

namespace {

void AddMesh(SceneMesh& mesh, const std::vector<Eigen::Vector3d>& positions,
             const std::vector<Eigen::Vector2f>& uvs, const std::vector<std::uint32_t>& indices,
             std::shared_ptr<const MipTexture> texture, Rgb factor, int tag_index,
             bool casts_shadow) {
  const size_t faces = indices.size() / 3;
  Surface surface;
  if (mesh.grey) {  // fold the factor into one-channel texels (or a grey factor)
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
  // Float vertices: what every backend draws (Embree's vertex buffer).
  surface.positions.reserve(3 * positions.size());
  for (const Eigen::Vector3d& p : positions) {
    for (int c = 0; c < 3; ++c) surface.positions.push_back(static_cast<float>(p[c]));
  }
  surface.indices.assign(indices.begin(), indices.begin() + 3 * faces);
  mesh.surfaces.push_back(std::move(surface));
  mesh.triangle_count += faces;
}

}  // namespace

bool SceneMesh::any_shadow_caster() const {
  for (const Surface& s : surfaces) {
    if (s.casts_shadow && !s.triangles.empty()) return true;
  }
  return false;
}

Eigen::Vector3d TagInstance::OffsetAt(double t_s) const {
  if (!rides) return Eigen::Vector3d::Zero();
  return rides->PositionAt(t_s) - rides->p_in_nav;
}

TagInstance TagInstance::At(double t_s) const {
  TagInstance moved = *this;
  if (!rides) return moved;
  const Eigen::Vector3d d = OffsetAt(t_s);
  moved.centre_in_nav += d;
  for (Eigen::Vector3d& c : moved.corners_in_nav) c += d;
  return moved;
}

std::vector<TagInstance> SceneMesh::TagsAt(double t_s) const {
  std::vector<TagInstance> out;
  out.reserve(tags.size());
  for (const TagInstance& t : tags) out.push_back(t.At(t_s));
  return out;
}

std::vector<float> SceneMesh::SurfacePositionsAt(size_t k, double t_s) const {
  const Surface& s = surfaces.at(k);
  if (s.tag_index < 0 || !tags[static_cast<size_t>(s.tag_index)].moves()) return s.positions;
  const Eigen::Vector3d d = tags[static_cast<size_t>(s.tag_index)].OffsetAt(t_s);
  std::vector<float> out(s.positions.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<float>(static_cast<double>(s.positions[i]) + d[static_cast<int>(i % 3)]);
  }
  return out;
}

bool SceneMesh::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double t_max, double time_s) const {
  // The index holds every surface where it was built; a moving tag is
  // elsewhere at time_s, so a world with moving tags (a plane, its tags and
  // models: few triangles) tests each triangle where it is.
  if (moving_surfaces.empty() && occlusion_index &&
      occlusion_index->triangle_count() == triangle_count) {
    return occlusion_index->Occluded(surfaces, origin, direction, t_max);
  }
  return OccludedBruteForce(origin, direction, t_max, time_s);
}

bool SceneMesh::OccludedBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                   double t_max, double time_s) const {
  std::vector<float> moved;
  for (size_t m = 0; m < surfaces.size(); ++m) {
    const Surface& s = surfaces[m];
    const float* positions = s.positions.data();
    if (std::find(moving_surfaces.begin(), moving_surfaces.end(), m) != moving_surfaces.end()) {
      moved = SurfacePositionsAt(m, time_s);
      positions = moved.data();
    }
    for (size_t f = 0; 3 * f + 2 < s.indices.size(); ++f) {
      if (internal::SegmentHitsTriangle(positions, s, f, origin, direction, t_max)) return true;
    }
  }
  return false;
}

void SceneMesh::BuildOcclusionIndex() {
  occlusion_index = std::make_shared<const OcclusionBvh>(surfaces);
}

}  // namespace geoloc::renderer
