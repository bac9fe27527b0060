#pragma once
// The ray tracer's render loop: for every band of rows of the film (in
// parallel, TBB; whole rows keep the camera table and the film sequential),
// for every sample, the Camera makes the ray, Embree intersects the
// EmbreeScene in packets of 16 (embree_packet_kernels.h), the Integrator
// shades, the Film accumulates. Every pixel is
// computed alone, in a fixed order, so the result does not depend on the
// thread count.
#include <string>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/embree_scene.h"
#include "geoloc/renderer/film.h"
#include "geoloc/renderer/integrator.h"

namespace geoloc::renderer {

struct EmbreeTracerOptions {
  int threads = 0;            // worker threads (0 = all cores)
  int tile_px = 16;           // rows per task (bands the width of the film), pixels
  bool packets = true;        // Embree ray packets of 16 (false: one ray at a time)
  bool simd = true;           // AVX2 kernels where the CPU has them (false: portable; same bits)
  std::string Check() const;  // empty when valid
};

class EmbreeTracer {
 public:
  // The stages must outlive the renderer.
  EmbreeTracer(const EmbreeScene& scene, const Camera& camera, const Integrator& integrator,
               EmbreeTracerOptions options = {});

  // `sample_poses` (nav_from_camera) holds one pose per sample index (all the same without
  // motion blur), or a single pose for all samples. The camera's whole window.
  Film Render(const std::vector<geometry::Rigid3d>& sample_poses) const;
  // Only `windows` (full-image pixels, inside the camera's window): one film
  // each, its size. A pixel gets the same value as in the whole window when
  // its window's columns start on a multiple of 16 from the camera window's
  // first column (the packets then hold the same rays) or at its end.
  // `moving_tags` (EmbreeMovingTags::scene) holds the moving tags' scene at
  // each sample's time, or one for all samples, or none (nothing moves):
  // each primary ray meets it after the static scene, the nearer hit kept.
  // Throws std::invalid_argument for a window outside the camera's.
  std::vector<Film> Render(const std::vector<geometry::Rigid3d>& sample_poses,
                           const std::vector<PixelWindow>& windows,
                           const std::vector<RTCSceneTy*>& moving_tags = {}) const;

  // The bare Embree loop: the same primary rays, tiles and threads, nothing
  // but intersection (rtcIntersect1 or rtcIntersect16) with the static
  // scene (no moving tag). Returns the number of rays that hit, so the work
  // cannot be optimised away.
  long long TraceOnly(const geometry::Rigid3d& nav_from_camera, bool packets) const;
  // A same-work loop for render_bench: the same primary rays,
  // tiles, threads and sample order as Render on the whole window, through
  // rtcIntersect16, then one bilinear tap of level 0 of the surface's texture
  // per hit (MipTexture::BilinearGrey; its factor where it has none), the
  // pixel's samples summed into a grey film. No ray differentials, footprint
  // filter, shading, shadow rays, depth, tag or moving tag. Grey worlds only
  // (std::logic_error otherwise); poses as for Render.
  Film TraceAndTap(const std::vector<geometry::Rigid3d>& sample_poses) const;

 private:
  const EmbreeScene& scene_;
  const Camera& camera_;
  const Integrator& integrator_;
  EmbreeTracerOptions options_;
};

}  // namespace geoloc::renderer
