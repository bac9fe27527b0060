#pragma once
// Rendered observations: each frame is rendered at the truth pose (the
// renderer), the AprilTag library finds the tags in it, and the GOI's and
// the target's tags (world.tags with role goi / target) become sightings;
// the navigation state comes from the same sensor simulator as the
// synthetic mode. Every detection failure is classified, never skipped in
// silence: out_of_view, partly_out_of_view, not_detected, high_hamming.
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/harness/imaging/frame_pipeline.h"
#include "geoloc/harness/sources/observation.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/renderer/frame_renderer.h"

namespace geoloc::harness {

struct RenderedSourceOptions {
  int render_threads = 0;            // renderer worker threads (0 = all cores)
  AprilTagDetectorOptions detector;  // families are taken from the world's tags
  int max_hamming = 0;  // detections needing more corrected bits are rejected (high_hamming)
  // Render frame k + 1 while frame k is detected (frames are observed in
  // order), so rendering and detection overlap.
  bool prefetch = true;
  // Detector instances on separate frames (harness/frame_pipeline.h): with
  // 2 or more, one thread renders ahead and each detector takes the next
  // rendered frame, the results handed back in frame order, the same as
  // with 1 (prefetch is then moot). 1: one detector in the caller's thread.
  int detectors = 1;
  std::string Check() const;  // empty when valid
};

// Per-frame timing and counts, for the throughput report.
struct RenderedFrameStats {
  double render_ms = 0.0;  // tracing, shading and the sensor model (may overlap detection)
  double wait_ms = 0.0;    // time Observe() waited for the frame's image (with detectors >= 2,
                           // and for its detections)
  // detection, on the detector's thread (with detectors >= 2 beside rendering)
  double detect_ms = 0.0;
  int detections = 0;          // every tag the detector reported
  int unknown_detections = 0;  // ids that no tag of the world carries
};

class RenderedObservationSource : public ObservationSource {
 public:
  // Throws with a message naming the field when the scenario has no world,
  // no GOI or target tag, or a bad detector setting. Without `options`, the
  // scenario's detector block and all cores (RenderedSourceOptionsFor), as
  // `geoloc run` uses; a default-constructed RenderedSourceOptions would
  // ignore that block.
  RenderedObservationSource(const scenes::Scenario& scenario, std::uint64_t seed,
                            std::uint64_t run_index);
  RenderedObservationSource(const scenes::Scenario& scenario, std::uint64_t seed,
                            std::uint64_t run_index, const RenderedSourceOptions& options);
  ~RenderedObservationSource() override;

  int frame_count() const override { return frame_count_; }
  FrameObservation Observe(int frame_index) override;

  // The last frame rendered (for --save-frames), and its stats.
  const renderer::RenderedFrame& last_frame() const { return *last_frame_; }
  const RenderedFrameStats& last_stats() const { return last_stats_; }
  // Every detection of the last frame, in its image's pixels.
  const std::vector<AprilTagDetection>& last_detections() const { return last_detections_; }
  const renderer::FrameRenderer& renderer() const { return *renderer_; }
  const RenderedSourceOptions& options() const { return options_; }  // families filled in
  // The simulated navigation log the frames are matched to (--export-dataset).
  const NavTimeline& navigation() const { return nav_; }

 private:
  PointSighting Sight(int tag_index, const std::vector<AprilTagDetection>& detections) const;

  scenes::Scenario scenario_;  // a copy: the render seed is set per run
  RenderedSourceOptions options_;
  std::unique_ptr<renderer::FrameRenderer> renderer_;
  std::unique_ptr<AprilTagDetector> detector_;
  std::unique_ptr<FramePipeline> pipeline_;  // detectors >= 2; before renderer_ in destruction
  NavTimeline nav_;
  std::uint64_t seed_ = 0, run_index_ = 0;  // the gimbal report's noise keys
  int frame_count_ = 0;
  scenes::GimbalTrack gimbal_track_;  // a gimbal's true angles: the renderer's (camera_pose.h)
  int goi_tag_ = -1;
  int target_tag_ = -1;
  std::vector<int> other_tags_;  // world.tags index of each scenario.other_targets item
  std::unique_ptr<renderer::RenderedFrame> last_frame_;
  std::future<renderer::RenderedFrame> pending_;  // the prefetched next frame
  int pending_index_ = -1;
  RenderedFrameStats last_stats_;
  std::vector<AprilTagDetection> last_detections_;
};

}  // namespace geoloc::harness
