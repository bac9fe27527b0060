#pragma once
// A bounding-volume hierarchy over a scene's triangles for the sidecar's
// line of sight (SceneMesh::Occluded), which tested every triangle: a
// 2048 x 2048 heightmap is 8.4 million of them for each tag of each frame.
//
// The answer is the brute force's: a segment is tested, with the same
// Moller-Trumbore arithmetic (renderer/src/segment_triangle.h), against
// every triangle whose box it passes through, and the boxes are padded
// (1 um plus 1e-9 of the coordinates' magnitude, then rounded outwards to
// float) so that rounding in the box test never drops a triangle the
// segment meets. The one case where the two
// can differ is one where the brute force's own answer is rounding noise: a
// segment lying within a triangle's plane, for which Moller-Trumbore's
// determinant is a rounding residue and it may accept a triangle the
// segment passes metres away from.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace geoloc::renderer {

struct Surface;

class OcclusionBvh {
 public:
  // Leaves hold at most this many triangles (the build splits at the median
  // of the longest axis of the triangles' centroids).
  static constexpr int kLeafTriangles = 4;

  explicit OcclusionBvh(const std::vector<Surface>& surfaces);

  // Whether any triangle of `surfaces` (those the index was built from)
  // meets origin + t direction, t in (0, t_max).
  bool Occluded(const std::vector<Surface>& surfaces, const Eigen::Vector3d& origin,
                const Eigen::Vector3d& direction, double t_max) const;

  size_t triangle_count() const { return refs_.size(); }
  size_t node_count() const { return nodes_.size(); }

 private:
  // 32 bytes a node, 8 a triangle: about 200 MB over the largest heightmap
  // (8.4 M triangles), beside the 2.3 GB its mesh takes.
  struct Node {
    float lo[3], hi[3];   // padded box, rounded outwards to float
    std::uint32_t first;  // leaf: first ref; inner: the second child (the first is this + 1)
    std::uint32_t count;  // leaf: refs; 0 for an inner node
  };
  struct Ref {
    std::uint32_t surface;
    std::uint32_t face;
  };
  std::vector<Node> nodes_;
  std::vector<Ref> refs_;
};

}  // namespace geoloc::renderer
