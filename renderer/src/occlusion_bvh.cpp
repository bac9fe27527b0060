#include "geoloc/renderer/occlusion_bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geoloc/renderer/scene_mesh.h"
#include "segment_triangle.h"

namespace geoloc::renderer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The segment origin + t d, t in [0, t_max], passes through the box.
bool SegmentMeetsBox(const float* lo, const float* hi, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& d, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double near = (lo[a] - o[a]) * inv, far = (hi[a] - o[a]) * inv;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  return true;
}

// The nearest float at or below (above) v.
float FloatDown(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float FloatUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

OcclusionBvh::OcclusionBvh(const std::vector<Surface>& surfaces) {
  struct Item {
    float centre[3];  // of the triangle's box: only orders the split
    Ref ref;
  };
  size_t total = 0;
  for (const Surface& s : surfaces) total += s.indices.size() / 3;
  if (surfaces.size() > std::numeric_limits<std::uint32_t>::max() ||
      total > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw std::length_error("OcclusionBvh: more triangles than 32-bit indices address");
  }
  const auto vertex = [&surfaces](const Ref& r, int k) {
    const Surface& s = surfaces[r.surface];
    return &s.positions[3 * static_cast<size_t>(s.indices[3 * static_cast<size_t>(r.face) + k])];
  };
  std::vector<Item> items;
  items.reserve(total);
  for (size_t si = 0; si < surfaces.size(); ++si) {
    for (size_t f = 0; 3 * f + 2 < surfaces[si].indices.size(); ++f) {
      Item it;
      it.ref = {static_cast<std::uint32_t>(si), static_cast<std::uint32_t>(f)};
      for (int a = 0; a < 3; ++a) {
        const float x = vertex(it.ref, 0)[a], y = vertex(it.ref, 1)[a], z = vertex(it.ref, 2)[a];
        it.centre[a] = 0.5f * (std::min({x, y, z}) + std::max({x, y, z}));
      }
      items.push_back(it);
    }
  }
  refs_.reserve(items.size());
  nodes_.reserve(items.empty() ? 0 : 2 * (items.size() / kLeafTriangles + 1));
  // Depth-first build: a node's first child follows it; its second child's
  // index is patched in when it is made. Children always come after their
  // parent, so one backward pass fills the inner boxes afterwards.
  struct Task {
    size_t begin, end;
    size_t parent;  // the node whose `first` this subtree's root goes in (kNone: none)
  };
  constexpr size_t kNone = std::numeric_limits<size_t>::max();
  std::vector<Task> stack;
  if (!items.empty()) stack.push_back({0, items.size(), kNone});
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    const size_t index = nodes_.size();
    if (task.parent != kNone) nodes_[task.parent].first = static_cast<std::uint32_t>(index);
    Node node{};
    const size_t n = task.end - task.begin;
    if (n <= static_cast<size_t>(kLeafTriangles)) {
      // The leaf's box, from its vertices, padded: rounding in
      // SegmentMeetsBox and in Moller-Trumbore is far below the pad, so no
      // triangle the segment meets is left out.
      double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
      for (size_t i = task.begin; i < task.end; ++i) {
        for (int k = 0; k < 3; ++k) {
          const float* p = vertex(items[i].ref, k);
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], static_cast<double>(p[a]));
            hi[a] = std::max(hi[a], static_cast<double>(p[a]));
          }
        }
        refs_.push_back(items[i].ref);
      }
      for (int a = 0; a < 3; ++a) {
        const double pad = 1e-6 + 1e-9 * std::max(std::abs(lo[a]), std::abs(hi[a]));
        node.lo[a] = FloatDown(lo[a] - pad);
        node.hi[a] = FloatUp(hi[a] + pad);
      }
      node.first = static_cast<std::uint32_t>(refs_.size() - n);
      node.count = static_cast<std::uint32_t>(n);
      nodes_.push_back(node);
      continue;
    }
    float clo[3] = {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity(),
                    std::numeric_limits<float>::infinity()};
    float chi[3] = {-clo[0], -clo[1], -clo[2]};
    for (size_t i = task.begin; i < task.end; ++i) {
      for (int a = 0; a < 3; ++a) {
        clo[a] = std::min(clo[a], items[i].centre[a]);
        chi[a] = std::max(chi[a], items[i].centre[a]);
      }
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a) {
      if (chi[a] - clo[a] > chi[axis] - clo[axis]) axis = a;
    }
    const size_t mid = task.begin + n / 2;
    std::nth_element(
        items.begin() + static_cast<std::ptrdiff_t>(task.begin),
        items.begin() + static_cast<std::ptrdiff_t>(mid),
        items.begin() + static_cast<std::ptrdiff_t>(task.end),
        [axis](const Item& x, const Item& y) { return x.centre[axis] < y.centre[axis]; });
    node.count = 0;
    nodes_.push_back(node);
    // The second child is built after the first (LIFO): pushed first.
    stack.push_back({mid, task.end, index});
    stack.push_back({task.begin, mid, kNone});
  }
  for (size_t i = nodes_.size(); i-- > 0;) {
    Node& node = nodes_[i];
    if (node.count > 0) continue;
    const Node& a = nodes_[i + 1];
    const Node& b = nodes_[node.first];
    for (int k = 0; k < 3; ++k) {
      node.lo[k] = std::min(a.lo[k], b.lo[k]);
      node.hi[k] = std::max(a.hi[k], b.hi[k]);
    }
  }
}

bool OcclusionBvh::Occluded(const std::vector<Surface>& surfaces, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, double t_max) const {
  if (nodes_.empty() || !(t_max > 0.0)) return false;
  std::array<std::uint32_t, 128> stack;
  size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t self = stack[--top];
    const Node& node = nodes_[self];
    if (!SegmentMeetsBox(node.lo, node.hi, origin, direction, t_max)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Ref r = refs_[i];
        if (internal::SegmentHitsTriangle(surfaces[r.surface], r.face, origin, direction, t_max)) {
          return true;
        }
      }
      continue;
    }
    stack[top++] = node.first;  // a median split keeps the depth near log2(n / 4) < 64
    stack[top++] = self + 1;
  }
  return false;
}

}  // namespace geoloc::renderer
