#pragma once
// The sidecar's segment-triangle test, one copy for the brute force
// (SceneMesh::OccludedBruteForce) and the BVH (occlusion_bvh.cpp), so that
// both answer with the same arithmetic on the same triangles.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>

#include "geoloc/renderer/scene_mesh.h"

namespace geoloc::renderer::internal {

// Whether triangle `face` of `s` meets origin + t direction, t in (0, t_max):
// Moller-Trumbore in double precision on the float vertices.
// `positions`: the surface's vertices (Surface::positions' layout), its own
// or a moving tag's where it is at a time (SceneMesh::SurfacePositionsAt).
inline bool SegmentHitsTriangle(const float* positions, const Surface& s, size_t face,
                                const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                double t_max) {
  Eigen::Vector3d v[3];
  for (int k = 0; k < 3; ++k) {
    const float* q = &positions[3 * static_cast<size_t>(s.indices[3 * face + k])];
    v[k] = Eigen::Vector3d(q[0], q[1], q[2]);
  }
  // Moller-Trumbore: origin + t d = v0 + a e1 + b e2.
  const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[2] - v[0];
  const Eigen::Vector3d p = direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;  // the segment lies in the triangle's plane
  const double inv = 1.0 / det;
  const Eigen::Vector3d s0 = origin - v[0];
  const double a = s0.dot(p) * inv;
  if (a < 0.0 || a > 1.0) return false;
  const Eigen::Vector3d q = s0.cross(e1);
  const double b = direction.dot(q) * inv;
  if (b < 0.0 || a + b > 1.0) return false;
  const double t = e2.dot(q) * inv;
  return t > 0.0 && t < t_max;
}

inline bool SegmentHitsTriangle(const Surface& s, size_t face, const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& direction, double t_max) {
  return SegmentHitsTriangle(s.positions.data(), s, face, origin, direction, t_max);
}

}  // namespace geoloc::renderer::internal
