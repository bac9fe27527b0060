#include "geoloc/harness/imaging/tag_grid_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "geoloc/renderer/osmesa_frame_renderer.h"

namespace geoloc::harness {
namespace {

// Each backend against the analytic centre. The max sits just above the
// detector's own worst error on exact drawings (0.294 px; docs/renderer.md,
// "The detector's own floor"), which no image source can beat.
constexpr double kCentreRmsBoundPx = 0.1;
constexpr double kCentreMaxBoundPx = 0.3;
constexpr double kCornerRmsBoundPx = 0.3;
// The two backends against each other: twice as tight as either must be
// against the truth. A per-view 0.1 px bound against the analytic centre
// would sit below the detector's floor.
constexpr double kBetweenRmsBoundPx = kCentreRmsBoundPx / 2;
constexpr double kBetweenMaxBoundPx = kCentreMaxBoundPx / 2;
constexpr double kGreyDiffBound = 1.0;

double MeanAbsDiff(const renderer::ImageU8& a, const renderer::ImageU8& b) {
  if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size()) {
    return INFINITY;
  }
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    sum += std::abs(static_cast<int>(a.pixels[i]) - static_cast<int>(b.pixels[i]));
  }
  return sum / static_cast<double>(std::max<size_t>(1, a.pixels.size()));
}

// The one detection of the view's tag in `image`; none when the detector
// finds no tag, several, or another id.
std::optional<AprilTagDetection> DetectTheTag(AprilTagDetector& detector,
                                              const renderer::ImageU8& image, int id) {
  const auto found = detector.Detect(image.pixels.data(), image.width, image.height);
  if (found.size() != 1 || found[0].id != id) return std::nullopt;
  return found[0];
}

std::string Fmt(const char* format, double a, double b) {
  char line[160];
  std::snprintf(line, sizeof line, format, a, b);
  return line;
}

}  // namespace

std::vector<renderer::TagViewCase> TagAcceptanceGrid(const std::string& ground_texture) {
  std::vector<renderer::TagViewCase> grid;
  for (double depression : {30.0, 45.0, 60.0}) {
    for (double range : {30.0, 60.0, 120.0}) {
      for (double size : {0.5, 1.0, 2.0}) {
        for (bool distortion : {false, true}) {
          for (int spp : {1, 4}) {
            renderer::TagViewCase c;
            c.depression_deg = depression;
            c.slant_range_m = range;
            c.tag_size_m = size;
            c.distortion = distortion;
            c.spp = spp;
            c.tag_yaw_deg = 10.0 + depression + range + 7 * size;
            c.ground_texture = ground_texture;
            c.seed = static_cast<std::uint64_t>(grid.size() + 1);
            grid.push_back(c);
          }
        }
      }
    }
  }
  return grid;
}

std::string TagCheckOptions::Check() const {
  if (threads < 1) return "threads must be >= 1";
  return "";
}

TagCheckResult CheckTagView(const renderer::TagViewCase& view_case, const TagCheckOptions& options,
                            AprilTagDetector& detector) {
  // Thrown as AprilTagDetector does for its options: the caller built them.
  if (const std::string bad = options.Check(); !bad.empty()) {
    throw std::invalid_argument("TagCheckOptions: " + bad);
  }
  TagCheckResult out;
  out.view = view_case;
  renderer::TagViewCase c = view_case;
  c.threads = options.threads;
  if (!options.noise) {
    c.electrons_at_white = 0.0;
    c.read_noise_e = 0.0;
  }
  // The view's flat ground and tag cast no shadow: both backends draw the
  // same image with shadows on or off.
  renderer::TagView view = renderer::RenderTagView(c);
  const renderer::ImageU8& embree_image = view.image;
  const Eigen::Vector2d offset(view.window.x0, view.window.y0);
  const std::optional<AprilTagDetection> a = DetectTheTag(detector, embree_image, c.id);
  if (a) {
    out.embree_detected = true;
    out.embree_centre_px = (a->centre_px + offset - view.truth.centre.px).norm();
    for (int k = 0; k < 4; ++k) {
      const double d = (a->corners_px[k] + offset - view.truth.corners[k].px).norm();
      out.embree_corner_max_px = std::max(out.embree_corner_max_px, d);
      out.embree_corner_sq_px2 += d * d;
    }
  }
  if (!options.both_backends) return out;
  const renderer::OsmesaFrameRenderer osmesa(view.scenario, options.threads, view.window);
  const renderer::ImageU8 osmesa_image = osmesa.RenderAt(view.nav_from_camera, 0).image;
  out.grey_diff = MeanAbsDiff(embree_image, osmesa_image);
  const std::optional<AprilTagDetection> b = DetectTheTag(detector, osmesa_image, c.id);
  if (b) {
    out.osmesa_detected = true;
    out.osmesa_centre_px = (b->centre_px + offset - view.truth.centre.px).norm();
    if (a) out.between_px = (a->centre_px - b->centre_px).norm();
  }
  return out;
}

TagGridSummary SummariseTagGrid(const std::vector<TagCheckResult>& results, bool both_backends) {
  TagGridSummary s;
  s.cases = static_cast<int>(results.size());
  double centre_sq = 0.0, corner_sq = 0.0, between_sq = 0.0, osmesa_sq = 0.0;
  int between_n = 0;
  for (const TagCheckResult& r : results) {
    if (r.embree_detected) {
      ++s.embree_detected;
      centre_sq += r.embree_centre_px * r.embree_centre_px;
      s.centre_max_px = std::max(s.centre_max_px, r.embree_centre_px);
      corner_sq += r.embree_corner_sq_px2;
      s.corner_max_px = std::max(s.corner_max_px, r.embree_corner_max_px);
    }
    if (!both_backends) continue;
    s.grey_diff_max = std::max(s.grey_diff_max, r.grey_diff);
    if (r.osmesa_detected) {
      ++s.osmesa_detected;
      osmesa_sq += r.osmesa_centre_px * r.osmesa_centre_px;
      s.osmesa_centre_max_px = std::max(s.osmesa_centre_max_px, r.osmesa_centre_px);
      if (r.embree_detected) {
        between_sq += r.between_px * r.between_px;
        s.between_max_px = std::max(s.between_max_px, r.between_px);
        ++between_n;
      }
    }
  }
  s.centre_rms_px = std::sqrt(centre_sq / std::max(1, s.embree_detected));
  s.corner_rms_px = std::sqrt(corner_sq / std::max(1, 4 * s.embree_detected));
  s.osmesa_centre_rms_px = std::sqrt(osmesa_sq / std::max(1, s.osmesa_detected));
  s.between_rms_px = std::sqrt(between_sq / std::max(1, between_n));
  const auto need = [&](bool ok, const std::string& line) {
    if (!ok) s.failures.push_back(line);
  };
  need(s.cases > 0, "no views");
  need(s.embree_detected == s.cases,
       Fmt("embree: %.0f of %.0f views detected", s.embree_detected, s.cases));
  need(s.centre_rms_px <= kCentreRmsBoundPx,
       Fmt("embree: centre %.3f px rms (bound %.1f)", s.centre_rms_px, kCentreRmsBoundPx));
  need(s.centre_max_px <= kCentreMaxBoundPx,
       Fmt("embree: centre %.3f px max (bound %.1f)", s.centre_max_px, kCentreMaxBoundPx));
  need(s.corner_rms_px <= kCornerRmsBoundPx,
       Fmt("embree: corners %.3f px rms (bound %.1f)", s.corner_rms_px, kCornerRmsBoundPx));
  if (both_backends) {
    need(s.osmesa_detected == s.cases,
         Fmt("osmesa: %.0f of %.0f views detected", s.osmesa_detected, s.cases));
    need(s.grey_diff_max < kGreyDiffBound,
         Fmt("grey difference %.3f max (bound %.1f)", s.grey_diff_max, kGreyDiffBound));
    need(s.osmesa_centre_rms_px <= kCentreRmsBoundPx,
         Fmt("osmesa: centre %.3f px rms (bound %.2f)", s.osmesa_centre_rms_px, kCentreRmsBoundPx));
    need(s.osmesa_centre_max_px <= kCentreMaxBoundPx,
         Fmt("osmesa: centre %.3f px max (bound %.2f)", s.osmesa_centre_max_px, kCentreMaxBoundPx));
    need(s.between_rms_px <= kBetweenRmsBoundPx,
         Fmt("osmesa vs embree: centre %.3f px rms (bound %.2f)", s.between_rms_px,
             kBetweenRmsBoundPx));
    need(s.between_max_px <= kBetweenMaxBoundPx,
         Fmt("osmesa vs embree: centre %.3f px max (bound %.2f)", s.between_max_px,
             kBetweenMaxBoundPx));
  }
  return s;
}

}  // namespace geoloc::harness
