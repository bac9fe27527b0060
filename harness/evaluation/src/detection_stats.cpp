#include "geoloc/harness/evaluation/detection_stats.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace geoloc::harness {

DetectionStats SummarizeDetections(const Observations& obs) {
  DetectionStats d;
  std::vector<double> axis_errors;
  for (const FrameObservation& f : obs.frames) {
    ++d.frames;
    for (const auto& [name, s] :
         {std::pair<const char*, const PointSighting&>{"goi", f.goi},
          std::pair<const char*, const PointSighting&>{"target", f.target}}) {
      const bool goi = std::string(name) == "goi";
      (goi ? d.goi_in_view : d.target_in_view) += s.in_view;
      (goi ? d.goi_detected : d.target_detected) += s.detected;
      if (s.detected && s.in_view) {
        const Eigen::Vector2d e = s.measured_px - s.truth_px;
        axis_errors.push_back(e.x());
        axis_errors.push_back(e.y());
        d.error_max_px = std::max(d.error_max_px, e.norm());
      }
      if (!s.detected && s.failure != "out_of_view") {
        ++d.misses[std::string(name) + "/" + s.failure];
      }
    }
  }
  d.error_px = Summarize(axis_errors);
  return d;
}

void Accumulate(DetectionStats& a, const DetectionStats& b) {
  const int n = a.error_px.count + b.error_px.count;
  ErrorStats e;
  e.count = n;
  if (n > 0) {
    const double sq = a.error_px.rms * a.error_px.rms * a.error_px.count +
                      b.error_px.rms * b.error_px.rms * b.error_px.count;
    e.mean = (a.error_px.mean * a.error_px.count + b.error_px.mean * b.error_px.count) / n;
    e.rms = std::sqrt(sq / n);
    e.std = n > 1 ? std::sqrt(std::max(0.0, (sq - n * e.mean * e.mean) / (n - 1))) : 0.0;
    e.max = std::max(a.error_px.max, b.error_px.max);
  }
  a.frames += b.frames;
  a.goi_in_view += b.goi_in_view;
  a.goi_detected += b.goi_detected;
  a.target_in_view += b.target_in_view;
  a.target_detected += b.target_detected;
  a.error_px = e;
  a.error_max_px = std::max(a.error_max_px, b.error_max_px);
  for (const auto& [k, v] : b.misses) a.misses[k] += v;
}

}  // namespace geoloc::harness
