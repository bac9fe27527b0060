#pragma once
// The second image backend: the scenario's world rasterised with OSMesa
// (Mesa's headless software GL, llvmpipe), cross-checking the Embree ray
// tracer (docs/renderer.md, "OSMesa backend"). Its peer over the same
// FrameSetup: the same scene mesh (triangles, textures and tag images), the
// same camera model, the same sample positions, the same SunSky light
// (shadows by a shadow map) and the same development (Develop); the
// sidecar is FrameSetup's, with "renderer": "osmesa".
//
// Image formation: an undistorted pinhole image is rasterised (fixed-function
// GL, float colour buffer, mip-mapped float textures with trilinear and
// anisotropic filtering) and every film sample is looked up in it. Without
// lens distortion the pinhole image is the film at n x n times its size
// (spp = n * n) with each pixel at one sample stratum's centre, so a sample
// is one pinhole pixel; with distortion the pinhole image covers the
// undistorted positions of all samples (from the ray table that
// CameraModel::NormalizedFromPixels made) at `distortion_oversample` pinhole
// pixels per sample pitch, and a sample is a bilinear lookup (OpenCV's
// remap, INTER_LINEAR, with a map from the camera model).
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/renderer/osmesa_context.h"

namespace geoloc::renderer {

struct OsmesaOptions {
  int llvmpipe_threads = 0;  // LP_NUM_THREADS before the context (0 = the renderer's threads)
  double distortion_oversample = 1.5;  // pinhole pixels per sample pitch when the lens distorts
  int max_tile_px = 4096;              // the pinhole image is drawn in tiles of at most this
  float max_anisotropy = 16.0f;        // texture anisotropy, capped by the driver (1 = trilinear)
  int shadow_map_px = 2048;            // sun shadow map side over the casters' extent, pixels
  std::string Check() const;           // empty when valid
};

struct OsmesaScene;
struct OsmesaView;

class OsmesaFrameRenderer final : public FrameRenderer {
 public:
  // `threads` 0 = all cores (CPU stages and, unless options say otherwise,
  // llvmpipe). `window` renders part of the image. Throws WorldError for a
  // bad scenario and OsmesaError when no OSMesa context can be made.
  explicit OsmesaFrameRenderer(const scenes::Scenario& scenario, int threads = 0,
                               PixelWindow window = {}, OsmesaOptions options = {});
  ~OsmesaFrameRenderer() override;

  const FrameSetup& setup() const override { return setup_; }
  const OsmesaContext& context() const { return *context_; }
  // Whether sun shadows are drawn (the scenario asks for them and something
  // casts one): by a shadow map, rasterised once along the sun.
  bool draws_shadows() const;

  RenderedFrame Render(int frame) const override;
  RenderedFrame RenderAt(const geometry::Rigid3d& nav_from_camera, int frame) const override;
  // FrameSetup's sidecar (the same truth), with "renderer": "osmesa".
  nlohmann::json Sidecar(
      const RenderedFrame& frame,
      const std::vector<std::pair<std::string, std::string>>& files) const override;

 private:
  // `sample_times` (one per pose, or one): where the moving tags are drawn
  // for each sample (PlaceMovingTags before each view is drawn).
  RenderedFrame Finish(const std::vector<geometry::Rigid3d>& sample_poses,
                       const std::vector<double>& sample_times,
                       const geometry::Rigid3d& nav_from_camera, int frame) const;
  Film RenderFilm(const std::vector<geometry::Rigid3d>& sample_poses,
                  const std::vector<double>& sample_times) const;

  FrameSetup setup_;
  int threads_;
  OsmesaOptions options_;
  std::unique_ptr<OsmesaContext> context_;
  std::unique_ptr<OsmesaScene> scene_;
  // One GL context and one set of vertex arrays (the moving tags' placed
  // per frame): one frame at a time.
  mutable std::mutex mutex_;
};

}  // namespace geoloc::renderer
