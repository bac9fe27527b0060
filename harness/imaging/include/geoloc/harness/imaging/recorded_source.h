#pragma once
// Recorded observations: the frames of a dataset (dataset.h), each decoded
// from its file and searched for the GOI's and the target's AprilTags with
// the detector of the rendered mode, and the navigation state interpolated
// from the dataset's log to the frame's time (plus the time offset), as the
// synthetic NavTimeline interpolates the simulated one. What is not known of
// a recording is left so: no truth pose, and a missed tag is `not_detected`
// or `high_hamming`, never `out_of_view`.
#include <memory>
#include <string>

#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/harness/sources/observation.h"
#include "geoloc/harness/sources/sensor_simulator.h"
#include "geoloc/renderer/image_io.h"

namespace geoloc::harness {

struct RecordedSourceOptions {
  AprilTagDetectorOptions detector;  // families are taken from the dataset's tags
  int max_hamming = 0;        // detections needing more corrected bits are rejected (high_hamming)
  std::string Check() const;  // empty when valid
};

// The detector settings of the manifest's `detector:` block (the same
// mapping as the rendered mode's, source_config.h).
RecordedSourceOptions RecordedSourceOptionsFor(const Dataset& dataset);

// A gimbal log's reported angles at `time_s` (log times): linear between the
// records about it, the pan along the shorter arc, held outside the log.
// `log.gimbal` must not be empty.
scenes::GimbalAngles GimbalAt(const NavigationLog& log, double time_s);

class RecordedObservationSource : public ObservationSource {
 public:
  // Throws scenes::InputError for bad options (naming the manifest).
  // `dataset` must outlive the source.
  RecordedObservationSource(const Dataset& dataset, const RecordedSourceOptions& options);
  ~RecordedObservationSource() override;

  int frame_count() const override { return static_cast<int>(dataset_.frames.size()); }
  // Decodes the frame (scenes::InputError naming frames.csv's line when it
  // cannot be decoded or its size is not the calibration's) and detects.
  FrameObservation Observe(int frame_index) override;

  const NavTimeline& navigation() const { return nav_; }
  // The frame the last Observe decoded (report.html's crops); empty before.
  const renderer::ImageU8& last_image() const { return last_image_; }

 private:
  PointSighting Sight(int tag_index, const std::vector<AprilTagDetection>& detections) const;

  const Dataset& dataset_;
  RecordedSourceOptions options_;
  std::unique_ptr<AprilTagDetector> detector_;
  NavTimeline nav_;
  renderer::ImageU8 last_image_;
};

}  // namespace geoloc::harness
