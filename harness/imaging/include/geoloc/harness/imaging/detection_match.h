#pragma once
// Which of a frame's AprilTag detections is a given tag, for the rendered
// and the recorded sources alike: the tag is its (family, id); a detection
// that corrected more than max_hamming bits is not trusted as it.
#include <string>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/harness/sources/observation.h"

namespace geoloc::harness {

// Fills `sighting` from the tag (family, id) among `detections`: the last
// one listed with that family and id is the tag's. Within max_hamming it
// sets detected, measured_px (its centre) and the detected corners; above,
// failure = "high_hamming". Returns whether a detection had the family and
// id; when none did, `sighting` is untouched and the caller names why.
bool MatchTagDetection(const std::vector<AprilTagDetection>& detections, const std::string& family,
                       int id, int max_hamming, PointSighting* sighting);

}  // namespace geoloc::harness
