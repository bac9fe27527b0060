#include "geoloc/renderer/tag_windows.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>

namespace geoloc::renderer {
namespace {

// AprilTag's threshold tile, decimated pixels (apriltag_quad_thresh.c, tilesz).
constexpr int kThresholdTilePx = 4;
// Embree's ray packet: full frames trace columns 16 at a time from the
// rendered area's first column (embree_tracer.cpp).
constexpr int kPacketColumns = 16;
// Points closer to the camera plane than this are clipped off, metres
// (camera-frame z): the projection of a print that straddles the plane.
constexpr double kNearZ = 1e-3;

// The pixels one decimated pixel stands for along an axis: AprilTag 3's
// image_u8_decimate turns 3 x 3 pixels into 2 x 2 at a factor of 1.5, else
// averages blocks of (int) factor.
double DecimationBlockPx(double quad_decimate) {
  return quad_decimate == 1.5 ? 1.5 : std::floor(quad_decimate);
}

using Polygon = std::vector<Eigen::Vector3d>;

// Sutherland-Hodgman: the part of a convex polygon where dot(n, p) >= c.
Polygon ClipAgainst(const Polygon& in, const Eigen::Vector3d& n, double c) {
  Polygon out;
  for (size_t i = 0; i < in.size(); ++i) {
    const Eigen::Vector3d& a = in[i];
    const Eigen::Vector3d& b = in[(i + 1) % in.size()];
    const double da = n.dot(a) - c, db = n.dot(b) - c;
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

bool Overlap(const PixelWindow& a, const PixelWindow& b) {
  return a.x0 < b.x0 + b.width && b.x0 < a.x0 + a.width && a.y0 < b.y0 + b.height &&
         b.y0 < a.y0 + a.height;
}

PixelWindow Union(const PixelWindow& a, const PixelWindow& b) {
  const int x0 = std::min(a.x0, b.x0), y0 = std::min(a.y0, b.y0);
  const int x1 = std::max(a.x0 + a.width, b.x0 + b.width);
  const int y1 = std::max(a.y0 + a.height, b.y0 + b.height);
  return {x0, y0, x1 - x0, y1 - y0};
}

int FloorTo(int v, int origin, int step) {
  const int r = v - origin;
  return origin + (r >= 0 ? r / step : -((-r + step - 1) / step)) * step;
}
int CeilTo(int v, int origin, int step) { return -FloorTo(-v, -origin, step); }

}  // namespace

std::string TagWindowOptions::Check() const {
  if (!(filter_margin_px >= 0.0) || !std::isfinite(filter_margin_px)) {
    return "filter_margin_px must be >= 0";
  }
  if (!(quad_decimate >= 1.0 && quad_decimate <= 16.0)) return "quad_decimate must be in [1, 16]";
  if (!(quad_sigma_px >= 0.0 && quad_sigma_px <= 10.0)) return "quad_sigma_px must be in [0, 10]";
  if (edge_points < 2 || edge_points > 1024) return "edge_points must be in [2, 1024]";
  if (!(clip_slack >= 0.0 && clip_slack <= 1.0)) return "clip_slack must be in [0, 1]";
  return "";
}

double TagWindowOptions::MarginPx() const {
  const double block = DecimationBlockPx(quad_decimate);
  // A pixel's threshold is the mid-range of the 3 x 3 tiles around its own:
  // pixels up to two tiles away decide it.
  const double threshold = 2.0 * kThresholdTilePx * block;
  // AprilTag's blur kernel is 4 sigma wide (made odd): it reaches 2 sigma + 1/2.
  const double blur = quad_sigma_px > 0.0 ? (std::ceil(2.0 * quad_sigma_px) + 1.0) * block : 0.0;
  // refine_edges samples quad_decimate + 1 px either side of an edge.
  const double refine = quad_decimate + 1.0;
  return filter_margin_px + threshold + blur + refine;
}

int TagWindowOptions::AlignYPx() const {
  const double block = DecimationBlockPx(quad_decimate);
  // A tile of 4 decimated pixels covers 4 * block source pixels (6 at 1.5).
  return static_cast<int>(std::lround(kThresholdTilePx * block));
}

int TagWindowOptions::AlignXPx() const { return std::lcm(kPacketColumns, AlignYPx()); }

TagWindowOptions TagWindowOptionsFor(const scenes::Scenario& scenario) {
  TagWindowOptions o;
  o.quad_decimate = scenario.detector.quad_decimate;
  o.quad_sigma_px = scenario.detector.quad_sigma;
  return o;
}

NormalizedBounds ImageNormalizedBounds(const scenes::CameraModel& model, const PixelWindow& area) {
  // The border of the area's pixels (their outer edges, -0.5 px), 64 points a side.
  std::vector<Eigen::Vector2d> border;
  const double u0 = area.x0 - 0.5, u1 = area.x0 + area.width - 0.5;
  const double v0 = area.y0 - 0.5, v1 = area.y0 + area.height - 0.5;
  constexpr int kPoints = 64;
  for (int i = 0; i <= kPoints; ++i) {
    const double t = static_cast<double>(i) / kPoints;
    border.emplace_back(u0 + t * (u1 - u0), v0);
    border.emplace_back(u0 + t * (u1 - u0), v1);
    border.emplace_back(u0, v0 + t * (v1 - v0));
    border.emplace_back(u1, v0 + t * (v1 - v0));
  }
  NormalizedBounds b{1e300, 1e300, -1e300, -1e300};
  for (const Eigen::Vector2d& xy : model.NormalizedFromPixels(border)) {
    b.x_min = std::min(b.x_min, xy.x());
    b.y_min = std::min(b.y_min, xy.y());
    b.x_max = std::max(b.x_max, xy.x());
    b.y_max = std::max(b.y_max, xy.y());
  }
  return b;
}

std::vector<PixelWindow> MergeOverlapping(std::vector<PixelWindow> windows) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t i = 0; i < windows.size() && !merged; ++i) {
      for (size_t j = i + 1; j < windows.size(); ++j) {
        if (Overlap(windows[i], windows[j])) {
          windows[i] = Union(windows[i], windows[j]);
          windows.erase(windows.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;  // the union may now overlap an earlier one: start again
          break;
        }
      }
    }
  }
  std::sort(windows.begin(), windows.end(), [](const PixelWindow& a, const PixelWindow& b) {
    return a.y0 != b.y0 ? a.y0 < b.y0 : a.x0 < b.x0;
  });
  return windows;
}

std::vector<PixelWindow> TagWindows(const scenes::CameraModel& model,
                                    const NormalizedBounds& bounds, const PixelWindow& area,
                                    const std::vector<geometry::Rigid3d>& sample_poses,
                                    const std::vector<TagInstance>& tags,
                                    const TagWindowOptions& options) {
  return TagWindows(model, bounds, area, sample_poses, std::vector<std::vector<TagInstance>>{tags},
                    options);
}

std::vector<PixelWindow> TagWindows(const scenes::CameraModel& model,
                                    const NormalizedBounds& bounds, const PixelWindow& area,
                                    const std::vector<geometry::Rigid3d>& sample_poses,
                                    const std::vector<std::vector<TagInstance>>& sample_tags,
                                    const TagWindowOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) {
    throw std::invalid_argument("TagWindowOptions: " + bad);
  }
  if (sample_tags.empty() ||
      (sample_tags.size() != 1 && sample_tags.size() != sample_poses.size())) {
    throw std::invalid_argument("TagWindows: give one tag list, or one per sample pose");
  }
  for (const std::vector<TagInstance>& t : sample_tags) {
    if (t.size() != sample_tags[0].size()) {
      throw std::invalid_argument("TagWindows: every sample's tag list holds the same tags");
    }
  }
  const double slack_x = options.clip_slack * (bounds.x_max - bounds.x_min);
  const double slack_y = options.clip_slack * (bounds.y_max - bounds.y_min);
  const double margin = options.MarginPx();
  const int ax = options.AlignXPx(), ay = options.AlignYPx();
  std::vector<PixelWindow> windows;
  for (size_t j = 0; j < sample_tags[0].size(); ++j) {
    double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
    for (size_t s = 0; s < sample_poses.size(); ++s) {
      // The tag where it is at this sample's time (a moving tag's motion
      // blur widens its window as the camera's does).
      const geometry::Rigid3d& nav_from_camera = sample_poses[s];
      const TagInstance& tag = sample_tags[sample_tags.size() == 1 ? 0 : s][j];
      const double half_quad = 0.5 * tag.spec.size_m;
      const double half_print = half_quad * tag.total_width_cells / tag.width_at_border_cells;
      Polygon print_in_nav;
      for (const auto& [sx, sy] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
        print_in_nav.push_back(tag.centre_in_nav +
                               half_print * (sx * tag.right_in_nav + sy * tag.down_in_nav));
      }
      Polygon p;
      for (const Eigen::Vector3d& c : print_in_nav) p.push_back(nav_from_camera.InverseApply(c));
      p = ClipAgainst(p, Eigen::Vector3d::UnitZ(), kNearZ);  // in front of the camera
      // The normalised bounds as planes through the optical centre: x >= x_min z, ...
      p = ClipAgainst(p, {1.0, 0.0, -(bounds.x_min - slack_x)}, 0.0);
      p = ClipAgainst(p, {-1.0, 0.0, bounds.x_max + slack_x}, 0.0);
      p = ClipAgainst(p, {0.0, 1.0, -(bounds.y_min - slack_y)}, 0.0);
      p = ClipAgainst(p, {0.0, -1.0, bounds.y_max + slack_y}, 0.0);
      for (size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector3d& a = p[i];
        const Eigen::Vector3d& b = p[(i + 1) % p.size()];
        for (int k = 0; k < options.edge_points; ++k) {
          // Straight in space, so straight in normalised coordinates.
          const Eigen::Vector3d q = a + (b - a) * (static_cast<double>(k) / options.edge_points);
          const Eigen::Vector2d px = model.PixelFromNormalized(q.head<2>() / q.z());
          u_min = std::min(u_min, px.x());
          u_max = std::max(u_max, px.x());
          v_min = std::min(v_min, px.y());
          v_max = std::max(v_max, px.y());
        }
      }
    }
    if (u_min > u_max) continue;  // nothing of the print in front and near the image
    // Pixel i covers [i - 0.5, i + 0.5]: the pixels the widened bounds touch.
    const int x_lo = static_cast<int>(std::floor(u_min - margin + 0.5));
    const int x_hi = static_cast<int>(std::floor(u_max + margin + 0.5)) + 1;  // exclusive
    const int y_lo = static_cast<int>(std::floor(v_min - margin + 0.5));
    const int y_hi = static_cast<int>(std::floor(v_max + margin + 0.5)) + 1;
    const int x0 = std::max(area.x0, FloorTo(x_lo, area.x0, ax));
    const int x1 = std::min(area.x0 + area.width, CeilTo(x_hi, area.x0, ax));
    const int y0 = std::max(area.y0, FloorTo(y_lo, area.y0, ay));
    const int y1 = std::min(area.y0 + area.height, CeilTo(y_hi, area.y0, ay));
    if (x1 > x0 && y1 > y0) windows.push_back({x0, y0, x1 - x0, y1 - y0});
  }
  return MergeOverlapping(std::move(windows));
}

ImageU8 ComposeWindows(const PixelWindow& area, int channels,
                       const std::vector<PixelWindow>& windows,
                       const std::vector<ImageU8>& images) {
  if (windows.size() != images.size()) {
    throw std::invalid_argument("ComposeWindows: one image per window");
  }
  ImageU8 out;
  out.width = area.width;
  out.height = area.height;
  out.channels = channels;
  out.pixels.assign(static_cast<size_t>(area.width) * area.height * channels, kTagWindowBackground);
  const auto row = [&](int y) {
    return &out.pixels[static_cast<size_t>(y) * area.width * channels];
  };
  // The borders first, one pixel outside each window; the windows then
  // overwrite any border that falls on a neighbouring window.
  for (const PixelWindow& w : windows) {
    const int x0 = std::max(0, w.x0 - area.x0 - 1),
              x1 = std::min(area.width, w.x0 - area.x0 + w.width + 1);
    const int y0 = std::max(0, w.y0 - area.y0 - 1),
              y1 = std::min(area.height, w.y0 - area.y0 + w.height + 1);
    for (int y = y0; y < y1; ++y) {
      const bool edge_row = y == w.y0 - area.y0 - 1 || y == w.y0 - area.y0 + w.height;
      for (int x = x0; x < x1; ++x) {
        const bool edge = edge_row || x == w.x0 - area.x0 - 1 || x == w.x0 - area.x0 + w.width;
        if (edge)
          std::fill_n(row(y) + static_cast<size_t>(x) * channels, channels, kTagWindowBorder);
      }
    }
  }
  for (size_t i = 0; i < windows.size(); ++i) {
    const PixelWindow& w = windows[i];
    const ImageU8& im = images[i];
    if (im.width != w.width || im.height != w.height || im.channels != channels) {
      throw std::invalid_argument("ComposeWindows: an image does not match its window");
    }
    for (int y = 0; y < w.height; ++y) {
      std::memcpy(row(w.y0 - area.y0 + y) + static_cast<size_t>(w.x0 - area.x0) * channels,
                  &im.pixels[static_cast<size_t>(y) * w.width * channels],
                  static_cast<size_t>(w.width) * channels);
    }
  }
  return out;
}

}  // namespace geoloc::renderer
