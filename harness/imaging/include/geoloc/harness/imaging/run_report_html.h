#pragma once
// report.html of `geoloc run` (html_report.h): the top view (top_view.h),
// the methods' results, the per-frame detection error, a few rendered
// frames cropped around the GOI's and the target's tags with the analytic
// and the detected corners drawn over them, and the scenario as run (the file after --set).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// One tag in one rendered frame: a crop of the frame around it and where the
// analytic and the detected tag lie (full-frame OpenCV pixels).
struct FrameSnapshot {
  int frame_index = 0;
  double time_s = 0.0;
  std::string object;  // "goi" or "target"
  // Crop pixel (x, y) is frame pixel (u0 + step x, v0 + step y): a crop of
  // at most kSnapshotMaxSidePx a side, every `step`-th pixel of the frame.
  int u0_px = 0, v0_px = 0, step = 1;
  renderer::ImageU8 crop;
  PointSighting sighting;  // the corners and centres
};

inline constexpr int kSnapshotMaxSidePx = 160;  // a crop's side, pixels (bounds report.html)

// Keeps crops of detected tags while the frames go by, and picks a few,
// evenly spaced over the frames in which each object was detected. Memory
// is bounded: at most 2 * kKept crops per object are held (when full, every
// other one is dropped and only every other offer after it is kept).
class FrameSnapshotCollector {
 public:
  static constexpr int kKept = 32;
  explicit FrameSnapshotCollector(int per_object = 2) : per_object_(per_object) {}
  // `image`: the frame the sightings of `frame` were detected in.
  void Offer(const FrameObservation& frame, const renderer::ImageU8& image);
  // Up to `per_object` snapshots of the GOI, then of the target, in frame order.
  std::vector<FrameSnapshot> Pick() const;

 private:
  struct Kept {
    std::vector<FrameSnapshot> snapshots;
    int stride = 1, offers = 0;
  };
  void Keep(Kept& kept, const FrameObservation& frame, const char* object, const PointSighting& s,
            const renderer::ImageU8& image);
  int per_object_;
  Kept goi_, target_;
};

// The page. `scenario_text`: the scenario as run, the file after --set (shown escaped);
// `snapshots`: FrameSnapshotCollector::Pick() (rendered mode; empty otherwise).
std::string RunReportHtml(const scenes::Scenario& scenario, const Observations& observations,
                          const RunResult& result, SourceMode mode, const std::string& failure,
                          const RunProvenance& provenance, const std::string& scenario_text,
                          const std::vector<FrameSnapshot>& snapshots);

}  // namespace geoloc::harness
