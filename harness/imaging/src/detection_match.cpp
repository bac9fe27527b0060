#include "geoloc/harness/imaging/detection_match.h"

namespace geoloc::harness {

bool MatchTagDetection(const std::vector<AprilTagDetection>& detections, const std::string& family,
                       int id, int max_hamming, PointSighting* sighting) {
  const AprilTagDetection* found = nullptr;
  for (const AprilTagDetection& d : detections) {
    if (d.family == family && d.id == id) found = &d;
  }
  if (!found) return false;
  if (found->hamming > max_hamming) {
    sighting->failure = "high_hamming";
    return true;
  }
  sighting->detected = true;
  sighting->measured_px = found->centre_px;
  sighting->detected_corners = true;
  sighting->detected_corners_px = found->corners_px;
  return true;
}

}  // namespace geoloc::harness
