#pragma once
// How well the detector saw the GOI and the target: detected centre against
// the analytic centre, and every miss counted by cause.
#include <map>
#include <string>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/evaluation/statistics.h"

namespace geoloc::harness {

struct DetectionStats {
  int frames = 0;
  int goi_in_view = 0, goi_detected = 0;
  int target_in_view = 0, target_detected = 0;
  // |detected - analytic| per axis (u and v pooled), pixels, over detections
  // of objects in view.
  ErrorStats error_px;
  double error_max_px = 0.0;          // largest |detected - analytic| (2-D norm), pixels
  std::map<std::string, int> misses;  // "goi/not_detected" -> count (out_of_view excluded)
};

DetectionStats SummarizeDetections(const Observations& observations);

// Adds `b` to `a` (for Monte Carlo totals); error_px is recomputed from the
// pooled second moments.
void Accumulate(DetectionStats& a, const DetectionStats& b);

}  // namespace geoloc::harness
