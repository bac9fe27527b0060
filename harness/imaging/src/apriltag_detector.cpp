#include "geoloc/harness/imaging/apriltag_detector.h"

#include <apriltag/apriltag.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geoloc/renderer/apriltag_family.h"

namespace geoloc::harness {
namespace {
// AprilTag's pixel centres are at (i + 0.5, j + 0.5); OpenCV's at (i, j).
constexpr double kAprilTagToOpenCvPx = -0.5;
constexpr std::uint8_t kFlatGrey = 128;
}  // namespace

std::string AprilTagDetectorOptions::Check() const {
  if (families.empty()) return "families must name at least one AprilTag family";
  if (threads < 1) return "threads must be >= 1";
  if (!(quad_decimate >= 1.0) || !std::isfinite(quad_decimate)) return "quad_decimate must be >= 1";
  if (!(quad_sigma >= 0.0) || !std::isfinite(quad_sigma)) return "quad_sigma must be >= 0";
  if (!(decode_sharpening >= 0.0) || !std::isfinite(decode_sharpening)) {
    return "decode_sharpening must be >= 0";
  }
  if (max_bits_corrected < 0 || max_bits_corrected > 3)
    return "max_bits_corrected must be in [0, 3]";
  return "";
}

AprilTagDetector::AprilTagDetector(const AprilTagDetectorOptions& options) : options_(options) {
  if (const std::string bad = options_.Check(); !bad.empty()) {
    throw std::invalid_argument("AprilTagDetectorOptions: " + bad);
  }
  for (const std::string& name : options_.families) {
    families_.push_back(std::make_unique<renderer::AprilTagFamily>(name));
  }
  detector_ = apriltag_detector_create();
  if (!detector_) throw std::runtime_error("apriltag_detector_create failed");
  detector_->nthreads = options_.threads;
  detector_->quad_decimate = static_cast<float>(options_.quad_decimate);
  detector_->quad_sigma = static_cast<float>(options_.quad_sigma);
  detector_->refine_edges = options_.refine_edges;
  detector_->decode_sharpening = options_.decode_sharpening;
  for (const auto& family : families_) {
    apriltag_detector_add_family_bits(detector_, family->get(), options_.max_bits_corrected);
  }
}

AprilTagDetector::~AprilTagDetector() {
  if (detector_) apriltag_detector_destroy(detector_);
}

std::vector<AprilTagDetection> AprilTagDetector::Detect(const std::uint8_t* grey, int width,
                                                        int height, int stride_px) {
  if (!grey || width <= 0 || height <= 0) {
    throw std::invalid_argument("AprilTagDetector::Detect: empty image");
  }
  image_u8_t image{width, height, stride_px > 0 ? stride_px : width,
                   const_cast<std::uint8_t*>(grey)};  // AprilTag only reads it
  zarray_t* found = apriltag_detector_detect(detector_, &image);
  std::vector<AprilTagDetection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    AprilTagDetection d;
    d.family = det->family->name;
    d.id = det->id;
    d.hamming = det->hamming;
    d.decision_margin = det->decision_margin;
    d.centre_px =
        Eigen::Vector2d(det->c[0], det->c[1]) + Eigen::Vector2d::Constant(kAprilTagToOpenCvPx);
    for (int k = 0; k < 4; ++k) {
      d.corners_px[k] = Eigen::Vector2d(det->p[k][0], det->p[k][1]) +
                        Eigen::Vector2d::Constant(kAprilTagToOpenCvPx);
    }
    out.push_back(d);
  }
  apriltag_detections_destroy(found);
  return out;
}

std::vector<AprilTagDetection> AprilTagDetector::DetectInWindows(
    const std::uint8_t* grey, int width, int height,
    const std::vector<renderer::PixelWindow>& windows) {
  if (!grey || width <= 0 || height <= 0) {
    throw std::invalid_argument("AprilTagDetector::DetectInWindows: empty image");
  }
  int x1 = 0, y1 = 0;
  for (const renderer::PixelWindow& w : windows) {
    if (!w.Check(width, height).empty() || w.width <= 0 || w.height <= 0) {
      throw std::invalid_argument(
          "AprilTagDetector::DetectInWindows: a window is not in the image");
    }
    x1 = std::max(x1, w.x0 + w.width);
    y1 = std::max(y1, w.y0 + w.height);
  }
  if (windows.empty()) return {};
  // Any flat value: AprilTag marks tiles of too little contrast "no edge".
  flat_.assign(static_cast<size_t>(width) * y1, kFlatGrey);
  for (const renderer::PixelWindow& w : windows) {
    for (int y = w.y0; y < w.y0 + w.height; ++y) {
      const size_t row = static_cast<size_t>(y) * width + w.x0;
      std::copy_n(grey + row, w.width, flat_.begin() + static_cast<std::ptrdiff_t>(row));
    }
  }
  return Detect(flat_.data(), x1, y1, width);
}

std::vector<std::uint8_t> DetectorGrey(const renderer::ImageU8& image) {
  if (image.channels == 1) return image.pixels;
  std::vector<std::uint8_t> grey(static_cast<size_t>(image.width) * image.height);
  for (size_t i = 0; i < grey.size(); ++i) {
    const std::uint8_t* p = &image.pixels[i * image.channels];
    grey[i] = image.channels < 3
                  ? p[0]
                  : static_cast<std::uint8_t>((299 * p[0] + 587 * p[1] + 114 * p[2] + 500) / 1000);
  }
  return grey;
}

}  // namespace geoloc::harness
