#pragma once
// RAII wrapper of the AprilTag 3 detector. Detections come back in OpenCV's
// pixel convention (docs/conventions.md): AprilTag puts pixel centres at
// (i + 0.5, j + 0.5), so its coordinates are shifted by -0.5 px on both
// axes here, and nowhere else.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geoloc/renderer/camera.h"
#include "geoloc/renderer/image_io.h"

struct apriltag_detector;

namespace geoloc::renderer {
class AprilTagFamily;
}

namespace geoloc::harness {

struct AprilTagDetectorOptions {
  std::vector<std::string> families = {"tag36h11"};  // AprilTag family names
  int threads = 1;                  // worker threads; >1 crashed intermittently (AprilTag 3.3: its
                                    // union-find races, AprilRobotics/apriltag#387)
  double quad_decimate = 1.0;       // image decimation for quad finding, >= 1 (1 = full resolution)
  double quad_sigma = 0.0;          // Gaussian blur before quad finding, pixels (0 = none)
  bool refine_edges = true;         // snap quad edges to strong gradients
  double decode_sharpening = 0.25;  // sharpening of the decoded bits, unitless
  int max_bits_corrected = 2;       // hamming distance the decoder accepts, bits

  std::string Check() const;  // empty when valid
};

struct AprilTagDetection {
  std::string family;
  int id = 0;
  int hamming = 0;               // bits corrected
  double decision_margin = 0.0;  // AprilTag's decoding confidence, grey levels
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // OpenCV pixel convention
  // Corners in AprilTag's order (counter-clockwise in the image, starting at
  // the printed tag's bottom-left), OpenCV pixel convention.
  std::array<Eigen::Vector2d, 4> corners_px{};
};

class AprilTagDetector {
 public:
  // Throws std::invalid_argument for bad options or an unknown family.
  explicit AprilTagDetector(const AprilTagDetectorOptions& options = {});
  ~AprilTagDetector();
  AprilTagDetector(const AprilTagDetector&) = delete;
  AprilTagDetector& operator=(const AprilTagDetector&) = delete;

  // 8-bit grey image, row-major, `stride_px` bytes per row (0 = width).
  // Not thread-safe: one detector per thread.
  std::vector<AprilTagDetection> Detect(const std::uint8_t* grey, int width, int height,
                                        int stride_px = 0);
  // The same on the pixels of `windows` only (the tag windows of
  // render.region: tags; rectangles of the width x height image), giving
  // what Detect gives on the whole image when the detector's view of each
  // tag lies in its window. The windows are put on a flat image (AprilTag
  // thresholds flat regions to "no edge" and skips them) that starts at the
  // image's pixel (0, 0) and ends at the windows' last row and column:
  // AprilTag's quad fit computes in float from the points' image
  // coordinates, so a window detected as an image of its own gives quads
  // rounded otherwise (measured: up to 0.12 px on the bundled overflight's
  // axis-aligned GOI tag). Throws std::invalid_argument for a window outside
  // the image.
  std::vector<AprilTagDetection> DetectInWindows(const std::uint8_t* grey, int width, int height,
                                                 const std::vector<renderer::PixelWindow>& windows);

 private:
  AprilTagDetectorOptions options_;
  std::vector<std::unique_ptr<renderer::AprilTagFamily>> families_;
  apriltag_detector* detector_ = nullptr;
  std::vector<std::uint8_t> flat_;  // DetectInWindows' image, kept between frames
};

// The detector's input from an 8-bit image: the image itself when grey;
// Rec. 601 luma, (299 R + 587 G + 114 B + 500) / 1000, of the first three
// channels when colour; the first channel of grey + alpha. One formula for
// rendered and recorded frames.
std::vector<std::uint8_t> DetectorGrey(const renderer::ImageU8& image);

}  // namespace geoloc::harness
