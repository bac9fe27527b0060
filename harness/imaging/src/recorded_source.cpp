#include "geoloc/harness/imaging/recorded_source.h"

#include <algorithm>
#include <utility>

#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/imaging/detection_match.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {

std::string RecordedSourceOptions::Check() const {
  if (max_hamming < 0) return "detector max_hamming must be >= 0";
  return detector.Check();
}

scenes::GimbalAngles GimbalAt(const NavigationLog& log, double time_s) {
  // Linear in time between the records about time_s, the pan along the
  // shorter arc (as the yaw, NavTimeline), held outside the log's span.
  const std::vector<estimator::NavMeasurement>& r = log.records;
  const auto next =
      std::upper_bound(r.begin(), r.end(), time_s,
                       [](double t, const estimator::NavMeasurement& m) { return t < m.time_s; });
  if (next == r.begin()) return log.gimbal.front();
  if (next == r.end()) return log.gimbal.back();
  const size_t j = static_cast<size_t>(next - r.begin());
  const scenes::GimbalAngles& a = log.gimbal[j - 1];
  const scenes::GimbalAngles& b = log.gimbal[j];
  const double w = (time_s - r[j - 1].time_s) / (r[j].time_s - r[j - 1].time_s);
  scenes::GimbalAngles g;
  g.pan_rad = a.pan_rad + w * geometry::WrapAngle(b.pan_rad - a.pan_rad);
  g.tilt_rad = a.tilt_rad + w * (b.tilt_rad - a.tilt_rad);
  return g;
}

RecordedSourceOptions RecordedSourceOptionsFor(const Dataset& dataset) {
  // The rendered mode's mapping of the detector block, on the dataset's view.
  const RenderedSourceOptions rendered = RenderedSourceOptionsFor(ScenarioView(dataset), 0);
  RecordedSourceOptions o;
  o.detector = rendered.detector;
  o.max_hamming = rendered.max_hamming;
  return o;
}

RecordedObservationSource::RecordedObservationSource(const Dataset& dataset,
                                                     const RecordedSourceOptions& options)
    : dataset_(dataset), options_(options), nav_(dataset.navigation.records) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw scenes::InputError(dataset.manifest.path + ": " + bad);
  }
  // The families of the dataset's tags, in their order (as the rendered
  // mode takes the world's).
  options_.detector.families.clear();
  for (const scenes::DatasetTag& t : dataset.manifest.tags) {
    std::vector<std::string>& f = options_.detector.families;
    if (std::find(f.begin(), f.end(), t.family) == f.end()) f.push_back(t.family);
  }
  try {
    detector_ = std::make_unique<AprilTagDetector>(options_.detector);
  } catch (const std::invalid_argument& e) {
    throw scenes::InputError(dataset.manifest.path + ": tags: " + e.what());
  }
}

RecordedObservationSource::~RecordedObservationSource() = default;

PointSighting RecordedObservationSource::Sight(
    int tag_index, const std::vector<AprilTagDetection>& detections) const {
  const scenes::DatasetTag& tag = dataset_.manifest.tags[tag_index];
  PointSighting s;
  // The detected corners serve report.html's crops; nothing estimates from them.
  if (!MatchTagDetection(detections, tag.family, tag.id, options_.max_hamming, &s)) {
    s.failure = "not_detected";
  }
  return s;
}

FrameObservation RecordedObservationSource::Observe(int k) {
  const DatasetFrame& frame = dataset_.frames[k];
  FrameObservation f;
  f.frame_index = k;
  f.time_s = frame.time_s;
  f.nav = nav_.At(frame.time_s + dataset_.time_offset_s);
  if (!dataset_.navigation.gimbal.empty()) {
    f.gimbal_reported = GimbalAt(dataset_.navigation, frame.time_s + dataset_.time_offset_s);
  }
  renderer::ImageU8 image;
  try {
    image = renderer::ReadImageU8(frame.path);
  } catch (const scenes::InputError& e) {
    throw scenes::InputError(frame.where + ": frame " + frame.file + ": " + e.what());
  }
  const scenes::CameraIntrinsics& cam = dataset_.camera.intrinsics;
  if (image.width != cam.width_px || image.height != cam.height_px) {  // changed since read
    throw scenes::InputError(frame.where + ": frame " + frame.file + " is " +
                             std::to_string(image.width) + " x " + std::to_string(image.height) +
                             " pixels, but the calibration " + dataset_.camera.size_where +
                             " is for " + std::to_string(cam.width_px) + " x " +
                             std::to_string(cam.height_px));
  }
  const std::vector<std::uint8_t> grey = DetectorGrey(image);
  const std::vector<AprilTagDetection> detections =
      detector_->Detect(grey.data(), image.width, image.height);
  f.goi = Sight(dataset_.manifest.goi_tag, detections);
  f.target = Sight(dataset_.manifest.target_tag, detections);
  last_image_ = std::move(image);
  return f;
}

}  // namespace geoloc::harness
