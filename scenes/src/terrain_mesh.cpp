#include "geoloc/scenes/terrain_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace geoloc::scenes {
namespace {

constexpr double kInside = 1e-12;  // footprint tolerance, relative to the triangle's size: rounding

double Cross(double an, double ae, double bn, double be) { return an * be - ae * bn; }

}  // namespace

TerrainMesh::TerrainMesh(std::vector<Eigen::Vector3d> positions,
                         std::vector<std::uint32_t> indices) {
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite()) {
      throw std::invalid_argument("TerrainMesh: vertex " + std::to_string(i) + " is not finite");
    }
  }
  double n_lo = std::numeric_limits<double>::infinity(), n_hi = -n_lo, e_lo = n_lo, e_hi = -n_lo;
  for (size_t f = 0; 3 * f + 2 < indices.size(); ++f) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = indices[3 * f + k];
      if (v >= positions.size()) {
        throw std::invalid_argument("TerrainMesh: index " + std::to_string(3 * f + k) + " is " +
                                    std::to_string(v) + ", past the " +
                                    std::to_string(positions.size()) + " vertices");
      }
      t.p[k] = positions[v];
    }
    t.n_lo = std::min({t.p[0].x(), t.p[1].x(), t.p[2].x()});
    t.n_hi = std::max({t.p[0].x(), t.p[1].x(), t.p[2].x()});
    t.e_lo = std::min({t.p[0].y(), t.p[1].y(), t.p[2].y()});
    t.e_hi = std::max({t.p[0].y(), t.p[1].y(), t.p[2].y()});
    // Seen edge-on from above (a wall, a sliver): no footprint to stand on.
    const double area = Cross(t.p[1].x() - t.p[0].x(), t.p[1].y() - t.p[0].y(),
                              t.p[2].x() - t.p[0].x(), t.p[2].y() - t.p[0].y());
    const double size = std::max(t.n_hi - t.n_lo, t.e_hi - t.e_lo);
    if (!(std::abs(area) > 1e-12 * size * size)) continue;
    n_lo = std::min(n_lo, t.n_lo);
    n_hi = std::max(n_hi, t.n_hi);
    e_lo = std::min(e_lo, t.e_lo);
    e_hi = std::max(e_hi, t.e_hi);
    tris_.push_back(t);
  }
  if (tris_.empty()) return;
  if (tris_.size() > std::numeric_limits<std::uint32_t>::max() / 2) {
    throw std::length_error("TerrainMesh: more triangles than 32-bit indices address");
  }
  // About one cell per triangle, square-ish cells; then coarser until the
  // index fits its cap.
  const double width_n = std::max(n_hi - n_lo, 1e-9), width_e = std::max(e_hi - e_lo, 1e-9);
  const double count = static_cast<double>(tris_.size());
  int cn = static_cast<int>(
      std::clamp(std::sqrt(count * width_n / width_e), 1.0, 1.0 * kMaxCellsPerSide));
  int ce = static_cast<int>(std::clamp(count / cn, 1.0, 1.0 * kMaxCellsPerSide));
  const long long cap =
      std::max<long long>(kMaxEntriesPerTriangle * static_cast<long long>(count), 1LL << 22);
  n0_ = n_lo;
  e0_ = e_lo;
  const auto range = [&](double lo, double hi, double origin, double cell, int cells, int* i0,
                         int* i1) {
    *i0 = std::clamp(static_cast<int>(std::floor((lo - origin) / cell)), 0, cells - 1);
    *i1 = std::clamp(static_cast<int>(std::floor((hi - origin) / cell)), 0, cells - 1);
  };
  for (;;) {
    cell_n_ = width_n / cn;
    cell_e_ = width_e / ce;
    long long entries = 0;
    for (const Tri& t : tris_) {
      int a0, a1, b0, b1;
      range(t.n_lo, t.n_hi, n0_, cell_n_, cn, &a0, &a1);
      range(t.e_lo, t.e_hi, e0_, cell_e_, ce, &b0, &b1);
      entries += static_cast<long long>(a1 - a0 + 1) * (b1 - b0 + 1);
    }
    if (entries <= cap || (cn == 1 && ce == 1)) break;
    cn = std::max(1, cn / 2);
    ce = std::max(1, ce / 2);
  }
  cells_n_ = cn;
  cells_e_ = ce;
  start_.assign(static_cast<size_t>(cn) * ce + 1, 0);
  for (const Tri& t : tris_) {
    int a0, a1, b0, b1;
    range(t.n_lo, t.n_hi, n0_, cell_n_, cn, &a0, &a1);
    range(t.e_lo, t.e_hi, e0_, cell_e_, ce, &b0, &b1);
    for (int a = a0; a <= a1; ++a) {
      for (int b = b0; b <= b1; ++b) ++start_[static_cast<size_t>(a) * ce + b + 1];
    }
  }
  for (size_t i = 1; i < start_.size(); ++i) start_[i] += start_[i - 1];
  entries_.resize(start_.back());
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < tris_.size(); ++i) {
    const Tri& t = tris_[i];
    int a0, a1, b0, b1;
    range(t.n_lo, t.n_hi, n0_, cell_n_, cn, &a0, &a1);
    range(t.e_lo, t.e_hi, e0_, cell_e_, ce, &b0, &b1);
    for (int a = a0; a <= a1; ++a) {
      for (int b = b0; b <= b1; ++b) {
        entries_[fill[static_cast<size_t>(a) * ce + b]++] = static_cast<std::uint32_t>(i);
      }
    }
  }
}

double TerrainMesh::PlaneDown(const Tri& t, double n, double e, bool* inside) {
  const double an = t.p[1].x() - t.p[0].x(), ae = t.p[1].y() - t.p[0].y();
  const double bn = t.p[2].x() - t.p[0].x(), be = t.p[2].y() - t.p[0].y();
  const double qn = n - t.p[0].x(), qe = e - t.p[0].y();
  const double det = Cross(an, ae, bn, be);
  const double l1 = Cross(qn, qe, bn, be) / det;
  const double l2 = Cross(an, ae, qn, qe) / det;
  if (inside) *inside = l1 >= -kInside && l2 >= -kInside && 1.0 - l1 - l2 >= -kInside;
  return t.p[0].z() + l1 * (t.p[1].z() - t.p[0].z()) + l2 * (t.p[2].z() - t.p[0].z());
}

template <class F>
void TerrainMesh::ForEachIn(double n0, double n1, double e0, double e1, const F& f) const {
  if (tris_.empty()) return;
  const int a0 = std::clamp(static_cast<int>(std::floor((n0 - n0_) / cell_n_)), 0, cells_n_ - 1);
  const int a1 = std::clamp(static_cast<int>(std::floor((n1 - n0_) / cell_n_)), 0, cells_n_ - 1);
  const int b0 = std::clamp(static_cast<int>(std::floor((e0 - e0_) / cell_e_)), 0, cells_e_ - 1);
  const int b1 = std::clamp(static_cast<int>(std::floor((e1 - e0_) / cell_e_)), 0, cells_e_ - 1);
  for (int a = a0; a <= a1; ++a) {
    for (int b = b0; b <= b1; ++b) {
      const size_t cell = static_cast<size_t>(a) * cells_e_ + b;
      for (std::uint32_t i = start_[cell]; i < start_[cell + 1]; ++i) f(tris_[entries_[i]]);
    }
  }
}

std::optional<double> TerrainMesh::DownAt(double north_m, double east_m) const {
  if (!std::isfinite(north_m) || !std::isfinite(east_m)) return std::nullopt;
  std::optional<double> best;
  ForEachIn(north_m, north_m, east_m, east_m, [&](const Tri& t) {
    if (north_m < t.n_lo || north_m > t.n_hi || east_m < t.e_lo || east_m > t.e_hi) return;
    bool inside = false;
    const double d = PlaneDown(t, north_m, east_m, &inside);
    if (inside && (!best || d < *best)) best = d;
  });
  return best;
}

std::optional<double> TerrainMesh::HighestDownOver(double north_m, double east_m,
                                                   double half_m) const {
  const double n_lo = north_m - half_m, n_hi = north_m + half_m;
  const double e_lo = east_m - half_m, e_hi = east_m + half_m;
  std::optional<double> best;
  ForEachIn(n_lo, n_hi, e_lo, e_hi, [&](const Tri& t) {
    if (t.n_hi < n_lo || t.n_lo > n_hi || t.e_hi < e_lo || t.e_lo > e_hi) return;
    // The footprint clipped to the square (Sutherland-Hodgman, four sides).
    std::vector<Eigen::Vector2d> poly = {t.p[0].head<2>(), t.p[1].head<2>(), t.p[2].head<2>()};
    const auto clip = [&poly](int axis, double bound, bool keep_below) {
      std::vector<Eigen::Vector2d> out;
      for (size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2d& a = poly[i];
        const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
        const bool ina = keep_below ? a[axis] <= bound : a[axis] >= bound;
        const bool inb = keep_below ? b[axis] <= bound : b[axis] >= bound;
        if (ina) out.push_back(a);
        if (ina != inb) out.push_back(a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis])));
      }
      poly = std::move(out);
    };
    clip(0, n_hi, true);
    if (!poly.empty()) clip(0, n_lo, false);
    if (!poly.empty()) clip(1, e_hi, true);
    if (!poly.empty()) clip(1, e_lo, false);
    for (const Eigen::Vector2d& q : poly) {
      const double d = PlaneDown(t, q.x(), q.y(), nullptr);
      if (!best || d < *best) best = d;
    }
  });
  return best;
}

std::optional<double> TerrainMesh::LargestRiseAlong(const Eigen::Vector3d& from,
                                                    const Eigen::Vector3d& to,
                                                    double* fraction) const {
  const Eigen::Vector3d d = to - from;
  std::optional<double> best;
  const auto triangle = [&](const Tri& t) {
    // The stretch of the track over t's footprint: each edge function is
    // linear in the segment's parameter.
    const double area = Cross(t.p[1].x() - t.p[0].x(), t.p[1].y() - t.p[0].y(),
                              t.p[2].x() - t.p[0].x(), t.p[2].y() - t.p[0].y());
    const double sign = area > 0.0 ? 1.0 : -1.0;
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 3 && lo <= hi; ++k) {
      const Eigen::Vector3d& a = t.p[k];
      const Eigen::Vector3d& b = t.p[(k + 1) % 3];
      const auto edge = [&](double s) {
        return sign * Cross(b.x() - a.x(), b.y() - a.y(), from.x() + s * d.x() - a.x(),
                            from.y() + s * d.y() - a.y());
      };
      const double f0 = edge(0.0), slope = edge(1.0) - f0;
      const double slack = -kInside * std::abs(area);
      if (slope == 0.0) {
        if (f0 < slack) hi = -1.0;
        continue;
      }
      const double t_at = (slack - f0) / slope;  // where edge(t) = slack
      if (slope > 0.0) {
        lo = std::max(lo, t_at);
      } else {
        hi = std::min(hi, t_at);
      }
    }
    if (lo > hi) return;
    for (const double s : {lo, hi}) {
      const Eigen::Vector3d p = from + s * d;
      const double rise = p.z() - PlaneDown(t, p.x(), p.y(), nullptr);
      if (!best || rise > *best) {
        best = rise;
        if (fraction) *fraction = s;
      }
    }
  };
  if (tris_.empty()) return std::nullopt;
  // The cells under the track, row by row of cells along north: the track's
  // east extent within each row's band.
  const double n_lo = std::min(from.x(), to.x()), n_hi = std::max(from.x(), to.x());
  const int a0 = std::clamp(static_cast<int>(std::floor((n_lo - n0_) / cell_n_)), 0, cells_n_ - 1);
  const int a1 = std::clamp(static_cast<int>(std::floor((n_hi - n0_) / cell_n_)), 0, cells_n_ - 1);
  for (int a = a0; a <= a1; ++a) {
    double s0 = 0.0, s1 = 1.0;
    if (d.x() != 0.0) {
      // The band [row a] of north, widened by a cell's hundredth against
      // rounding at its edges, along the segment; the outer rows open-ended.
      const double band_lo =
          a == 0 ? -std::numeric_limits<double>::infinity() : n0_ + (a - 0.01) * cell_n_;
      const double band_hi =
          a == cells_n_ - 1 ? std::numeric_limits<double>::infinity() : n0_ + (a + 1.01) * cell_n_;
      double u0 = (band_lo - from.x()) / d.x(), u1 = (band_hi - from.x()) / d.x();
      if (u0 > u1) std::swap(u0, u1);
      s0 = std::max(0.0, u0);
      s1 = std::min(1.0, u1);
      if (s0 > s1) continue;
    }
    const double ea = from.y() + s0 * d.y(), eb = from.y() + s1 * d.y();
    const double row_n = n0_ + (a + 0.5) * cell_n_;
    ForEachIn(row_n, row_n, std::min(ea, eb) - 0.01 * cell_e_, std::max(ea, eb) + 0.01 * cell_e_,
              triangle);
  }
  return best;
}

}  // namespace geoloc::scenes
