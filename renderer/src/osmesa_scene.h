#pragma once
// The OSMesa backend's GL side (internal): the scene mesh as GL vertex
// arrays and float textures (osmesa_scene.cpp), the sun's shadow map
// (osmesa_shadow_map.cpp), and the passes that draw a pinhole view and
// resample it into the film (osmesa_passes.cpp). osmesa_frame_renderer.h
// says how the image is formed.
#include <GL/gl.h>

#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/film.h"
#include "geoloc/renderer/osmesa_context.h"
#include "geoloc/renderer/scene_mesh.h"
#include "geoloc/renderer/sun_sky.h"
#include "geoloc/scenes/camera_model.h"

namespace geoloc::renderer {

// GL colours carry radiance / kRadianceScale: fixed-function vertex colours
// clamp at 1, and the SunSky radiance of a white surface reaches
// sun_irradiance + sky_ambient (1.15 by default).
constexpr float kRadianceScale = 4.0f;
constexpr int kMarginPx = 2;                  // pinhole image margin around the samples, px
constexpr double kMaxPinholePixels = 48.0e6;  // the pinhole image's size cap, pixels
constexpr double kNearFraction = 0.5;         // near plane at this times the nearest box
constexpr double kMinNearOfFar = 1e-5;        // near >= far * this (depth precision)

// A box of pinhole pixels, [x0, x1) x [y0, y1).
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The undistorted pinhole image GL draws for a group of samples.
struct OsmesaView {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;  // OpenCV intrinsics, pinhole pixels
  int width = 0, height = 0;                      // pinhole pixels
  // Aligned (no distortion): sample s of film pixel (x, y) is pinhole pixel
  // (n x + s % n, n y + s / n) for the all-samples view (n = strata per
  // axis), (x, y) for a one-sample view (n = 1). Otherwise a bilinear lookup
  // at (fx x_s + cx, fy y_s + cy), (x_s, y_s) from the ray table.
  bool aligned = false;
  int n = 1;
  std::vector<int> samples;  // the samples this view serves
};

// The mesh as GL draws it, and the per-frame buffers.
struct OsmesaScene {
  struct Batch {
    GLuint texture = 0;  // 0 = uniform colour
    bool clamp = false;
    size_t first = 0;  // first triangle
    size_t count = 0;
    bool tag = false;
    size_t surface = 0;  // SceneMesh::surfaces index
    bool moves = false;  // a moving tag's (SceneMesh::moving_surfaces): PlaceMovingTags
  };
  // Per triangle, in batch order.
  std::vector<double> p;              // 9: vertices, nav metres (the mesh's float positions)
  std::vector<double> normal;         // 3: unit geometric normal
  std::vector<double> box;            // 6: bounding box min xyz, max xyz
  std::vector<float> factor;          // 3: base colour factor (or albedo)
  std::vector<float> tag_code;        // 1: alpha that codes the tag index
  std::vector<float> uv;              // 6: texture coordinates (u right, v down)
  std::vector<unsigned char> caster;  // 1: casts sun shadows (Surface::casts_shadow)
  std::vector<Batch> batches;         // tags last
  std::vector<GLuint> textures;
  int tag_count = 0;
  Eigen::Vector3d sun = Eigen::Vector3d::Zero();  // towards the sun, NED
  double e_sun = 0.0, e_sky = 0.0, sky = 0.0;
  float anisotropy = 1.0f;

  // Sun shadows: the casters rasterised once along the sun (orthographic),
  // keeping per texel the caster surface nearest the sun; a point is in
  // shadow where a caster lies further towards the sun than the point.
  struct ShadowMap {
    bool enabled = false;
    Eigen::Vector3d e1, e2, s;  // map axes (perpendicular to the sun) and the sun, NED
    double a0 = 0.0, b0 = 0.0;  // map corner along e1, e2, metres
    double texel_m = 0.0;       // texel size, metres
    int size = 0;               // texels per side
    std::vector<float> top;     // per texel (row 0 at b0): the casters' largest s . p, -inf = none
    double bias_m = 0.0;        // a point is shadowed when top > s . p + bias_m
  } shadow;

  OsmesaView all;                  // every sample at one pose
  std::vector<OsmesaView> single;  // one view per sample (motion blur)

  // Per frame.
  std::vector<float> xyz;        // 9 per triangle: GL eye coordinates
  std::vector<float> rgba;       // 12 per triangle
  std::vector<float> rgba_sky;   // 12 per triangle: sky light only (shadowed), with shadows
  std::vector<float> image_sky;  // pinhole RGBA in sky light only, when something is shadowed
  std::vector<unsigned char> shadowed;  // pinhole pixels the shadow map puts in shadow
  PixelBox shadowed_box;                // their bounding box (empty: x0 >= x1)
  std::vector<float> tile;
  std::vector<float> tile_depth;
  std::vector<float> image;  // pinhole RGBA, row 0 at the top
  std::vector<float> depth;  // pinhole camera-frame z, metres (+inf = sky)
};

// The mesh's triangles (tags last, for their polygon offset) with their
// vertex data, and its textures uploaded, mip-mapped, into the context.
// Throws OsmesaError when the driver cannot.
void UploadScene(const SceneMesh& mesh, const SunSkyOptions& light, float max_anisotropy,
                 OsmesaContext& context, OsmesaScene& scene);

// Moves the moving tags' triangles (p and box; their normals, colours and
// texture coordinates do not change) to where they are at t_s
// (SceneMesh::SurfacePositionsAt, the positions the ray tracer draws).
// UploadScene places them at time 0, their tracks' starts.
void PlaceMovingTags(const SceneMesh& mesh, double t_s, OsmesaScene& scene);

// The pinhole view that serves `samples` (strata per axis `strata`) of the
// camera's film: aligned with the samples without distortion, else covering
// their undistorted positions at `distortion_oversample` pixels per pitch.
OsmesaView MakeView(const TabulatedCamera& camera, const scenes::CameraIntrinsics& intrinsics,
                    double distortion_oversample, const std::vector<int>& samples, int strata);

// Rasterises the casters once along the sun (scene.shadow); `offset_m` is
// the ray tracer's shadow-ray offset, which the bias includes.
void BuildShadowMap(OsmesaScene& scene, OsmesaContext& context, int shadow_map_px, double offset_m);
// Marks the view's pixels in shadow (scene.shadowed, .shadowed_box) from the
// depth DrawView left; false when none is.
bool ShadowMask(OsmesaScene& scene, const OsmesaView& view,
                const geometry::Rigid3d& nav_from_camera, int threads);

// Draws the view at the pose into scene.image and scene.depth (in tiles of
// at most max_tile_px), with a sky-light-only pass for the shadowed pixels.
void DrawView(OsmesaScene& scene, OsmesaContext& context, const OsmesaView& view,
              const geometry::Rigid3d& nav_from_camera, int max_tile_px, int threads);
// The view's samples into the film, in sample order (as the ray tracer adds
// them), with the central sample's depth and tag.
void ResolveView(const OsmesaScene& scene, const OsmesaView& view, const TabulatedCamera& camera,
                 Film& film, int threads);

int OsmesaThreadCount(int requested);  // 0 = all cores

}  // namespace geoloc::renderer
