#pragma once
// The image-trust checks of docs/renderer.md, over a grid of viewing
// geometries: a tag rendered at a known pose, detected by the AprilTag
// library, against the analytic pixels of its centre and corners (the
// renderer's acceptance), and, with both backends, the Embree and OSMesa
// images of the same noise-free view against each other (the second
// backend's acceptance). Used by `geoloc check`, the tests and the benches.
#include <string>
#include <vector>

#include "geoloc/harness/imaging/apriltag_detector.h"
#include "geoloc/renderer/tag_view.h"

namespace geoloc::harness {

// Depression 30/45/60 deg x slant range 30/60/120 m x tag 0.5/1/2 m x
// distortion off/on x 1/4 spp: 108 views, each with its own yaw and seed.
std::vector<renderer::TagViewCase> TagAcceptanceGrid(const std::string& ground_texture);

struct TagCheckOptions {
  bool both_backends = false;  // also render each view with OSMesa
  bool noise = true;           // sensor noise (the backend comparison is made without)
  int threads = 1;             // render threads per view
  std::string Check() const;   // empty when valid
};

struct TagCheckResult {
  renderer::TagViewCase view;
  bool embree_detected = false;       // exactly one tag, the right id
  double embree_centre_px = 0.0;      // detected vs analytic centre, pixels
  double embree_corner_max_px = 0.0;  // worst corner, pixels
  double embree_corner_sq_px2 = 0.0;  // sum of the four corners' squared errors, px^2
  bool osmesa_detected = false;       // both_backends only, from here on
  double osmesa_centre_px = 0.0;      // OSMesa detection vs analytic centre, pixels
  double between_px = 0.0;            // OSMesa vs Embree detected centre, pixels
  double grey_diff = 0.0;             // mean absolute 8-bit difference of the two images
};

// Throws std::invalid_argument ("TagCheckOptions: ...") when options.Check()
// fails, before anything renders.
TagCheckResult CheckTagView(const renderer::TagViewCase& view, const TagCheckOptions& options,
                            AprilTagDetector& detector);

// Figures over a grid, with the acceptance bounds they are held to.
struct TagGridSummary {
  int cases = 0;
  int embree_detected = 0;
  double centre_rms_px = 0.0, centre_max_px = 0.0;  // Embree vs analytic
  double corner_rms_px = 0.0, corner_max_px = 0.0;
  int osmesa_detected = 0;  // both backends only, from here on
  double osmesa_centre_rms_px = 0.0, osmesa_centre_max_px = 0.0;  // OSMesa vs analytic
  double between_rms_px = 0.0, between_max_px = 0.0;
  double grey_diff_max = 0.0;
  // Empty when every bound holds, else one line per failed bound.
  std::vector<std::string> failures;
};

// Bounds: every view detected; centre <= 0.1 px rms and 0.3 px max; corners
// <= 0.3 px rms. With both backends: every view detected by OSMesa too, per
// view a grey difference < 1.0, OSMesa's centre within the same 0.1 px rms
// and 0.3 px max of the analytic one, and the two backends' centres within
// 0.05 px rms and 0.15 px max of each other.
TagGridSummary SummariseTagGrid(const std::vector<TagCheckResult>& results, bool both_backends);

}  // namespace geoloc::harness
