#pragma once
// The ray tracer's per-packet kernels (docs/renderer.md, "Ray tracer"): a
// camera row's primary rays into an Embree packet of 16, and the packet's
// hits as texture and shading lanes. Each has an AVX2 form (chosen at run
// time, cpu_features.h) and a portable twin that gives the same bits.
// Internal to the Embree backend.
#include <embree3/rtcore.h>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/embree_scene.h"
#include "geoloc/renderer/integrator.h"

namespace geoloc::renderer {

// Embree asks for flush-to-zero and denormals-are-zero in every thread that
// traces. A task sets them for its own duration and gives the thread its
// mode back after: TBB may run the task on the caller's thread, whose later
// arithmetic (a JSON writer printing a denormal double) must not change.
class ScopedFlushToZero {
 public:
  ScopedFlushToZero();
  ~ScopedFlushToZero();
  ScopedFlushToZero(const ScopedFlushToZero&) = delete;
  ScopedFlushToZero& operator=(const ScopedFlushToZero&) = delete;

 private:
  unsigned int saved_csr_;  // MXCSR before
};

// nav_from_camera in the float the rays are made in.
struct NavFromCameraF {
  float R_nav_from_camera[3][3];
  float p_in_nav[3];  // the camera's optical centre, NED metres
  explicit NavFromCameraF(const geometry::Rigid3d& nav_from_camera) {
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        R_nav_from_camera[i][j] = static_cast<float>(nav_from_camera.rotation(i, j));
      }
      p_in_nav[i] = static_cast<float>(nav_from_camera.translation[i]);
    }
  }
  // R * (x, y, z)
  void Rotate(float x, float y, float z, float out[3]) const {
    for (int i = 0; i < 3; ++i) {
      out[i] =
          R_nav_from_camera[i][0] * x + R_nav_from_camera[i][1] * y + R_nav_from_camera[i][2] * z;
    }
  }
};

// Directions (and, with kDifferentials, their pixel derivatives) of the
// packet's primary rays in nav, structure of arrays.
struct PacketRays {
  alignas(64) float dir[3][kPacketSize];
  alignas(64) float ddx[3][kPacketSize];
  alignas(64) float ddy[3][kPacketSize];
};

// The primary rays of pixels x0 .. x0 + count - 1 of a camera row, into the
// Embree packet: shared by the renderer and the bare loop, so that both
// trace the same rays. Lanes past `count` repeat pixel x0 and are invalid.
// `simd` false forces the portable kernel (same bits).
template <bool kDifferentials>
void FillPrimaryRays(const NavFromCameraF& pose, const CameraRay* row, int x0, int count, bool simd,
                     RTCRayHit16& rh, int* valid, PacketRays& rays);

// Grey fast path, after intersection: the hits of the packet as texture
// lanes and shading lanes. Returns the mask of lanes that met a surface.
unsigned PacketHits(const NavFromCameraF& pose, const RTCRayHit16& rh, const PacketRays& rays,
                    int count, bool simd, HitLanes& hits, ShadingLanes& shading);

}  // namespace geoloc::renderer
