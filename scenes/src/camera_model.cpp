#include "geoloc/scenes/camera_model.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>

#include "geoloc/scenes/message_number.h"

namespace geoloc::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Num(double value) { return MessageNumber(value, 10); }

cv::Matx33d CameraMatrix(const CameraIntrinsics& k) {
  return cv::Matx33d(k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0);
}

// OpenCV order: k1, k2, p1, p2, k3.
cv::Matx<double, 5, 1> DistortionCoefficients(const Distortion& d) {
  return cv::Matx<double, 5, 1>(d.k1, d.k2, d.p1, d.p2, d.k3);
}

// Enough iterations that the fixed point converges to machine precision for
// any distortion a real lens has; the EPS test (reprojection error in pixels)
// stops it early once it has.
const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100,
                                          1e-14);

}  // namespace

std::string CameraIntrinsics::Check() const {
  if (width_px <= 0) {
    return "width_px must be > 0 (got " + std::to_string(width_px) +
           "); use the image width in pixels";
  }
  if (height_px <= 0) {
    return "height_px must be > 0 (got " + std::to_string(height_px) +
           "); use the image height in pixels";
  }
  // Bounds before any image is allocated: 16384 px a side and 64 Mpx cover
  // every machine-vision camera and keep one film under 1 GiB.
  if (width_px > kMaxImageSidePx || height_px > kMaxImageSidePx ||
      static_cast<long long>(width_px) * height_px > kMaxImagePixels) {
    return "width_px x height_px: " + std::to_string(width_px) + " x " + std::to_string(height_px) +
           " px is over the limit of " + std::to_string(kMaxImageSidePx) + " px a side and " +
           std::to_string(kMaxImagePixels >> 20) +
           " Mpx; give width_px and height_px of a real "
           "camera";
  }
  if (!std::isfinite(fx_px) || !(fx_px > 0.0)) {
    return "fx_px must be finite and > 0 (got " + Num(fx_px) +
           "); use the focal length in pixels, (width_px / 2) / tan(horizontal fov / 2)";
  }
  if (!std::isfinite(fy_px) || !(fy_px > 0.0)) {
    return "fy_px must be finite and > 0 (got " + Num(fy_px) +
           "); use the focal length in pixels, (height_px / 2) / tan(vertical fov / 2)";
  }
  if (!std::isfinite(cx_px)) {
    return "cx_px must be finite (got " + Num(cx_px) +
           "); use the principal point, (width_px - 1) / 2 for the image centre";
  }
  if (!std::isfinite(cy_px)) {
    return "cy_px must be finite (got " + Num(cy_px) +
           "); use the principal point, (height_px - 1) / 2 for the image centre";
  }
  const struct {
    const char* name;
    double value;
  } coefficients[] = {{"k1", distortion.k1},
                      {"k2", distortion.k2},
                      {"p1", distortion.p1},
                      {"p2", distortion.p2},
                      {"k3", distortion.k3}};
  for (const auto& c : coefficients) {
    if (!std::isfinite(c.value)) {
      return std::string("distortion.") + c.name + " must be finite (got " + Num(c.value) +
             "); use 0 for no distortion";
    }
  }
  return "";
}

CameraIntrinsics CameraIntrinsics::FromFieldOfView(int width_px, int height_px, double fov_deg,
                                                   bool fov_is_horizontal) {
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  const double span_px = fov_is_horizontal ? width_px : height_px;
  const double half_fov_rad = 0.5 * fov_deg * kPi / 180.0;
  const double f = 0.5 * span_px / std::tan(half_fov_rad);
  k.fx_px = f;
  k.fy_px = f;
  k.cx_px = 0.5 * (width_px - 1);
  k.cy_px = 0.5 * (height_px - 1);
  return k;
}

CameraModel::CameraModel(const CameraIntrinsics& intrinsics) : intrinsics_(intrinsics) {
  const std::string problem = intrinsics_.Check();
  if (!problem.empty()) {
    throw std::invalid_argument(problem);
  }
}

std::optional<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& p_in_camera) const {
  if (!(p_in_camera.z() > 0.0)) {
    return std::nullopt;
  }
  const std::vector<cv::Point3d> object = {
      cv::Point3d(p_in_camera.x(), p_in_camera.y(), p_in_camera.z())};
  std::vector<cv::Point2d> image;
  const cv::Vec3d zero(0.0, 0.0, 0.0);
  cv::projectPoints(object, zero, zero, CameraMatrix(intrinsics_),
                    DistortionCoefficients(intrinsics_.distortion), image);
  return Eigen::Vector2d(image[0].x, image[0].y);
}

std::vector<std::optional<Eigen::Vector2d>> CameraModel::ProjectAll(
    const std::vector<Eigen::Vector3d>& p_in_camera) const {
  std::vector<std::optional<Eigen::Vector2d>> out(p_in_camera.size());
  std::vector<cv::Point3d> object;
  object.reserve(p_in_camera.size());
  for (const Eigen::Vector3d& p : p_in_camera) {
    if (p.z() > 0.0) object.emplace_back(p.x(), p.y(), p.z());  // Project's test
  }
  if (object.empty()) {
    return out;
  }
  std::vector<cv::Point2d> image;
  const cv::Vec3d zero(0.0, 0.0, 0.0);
  cv::projectPoints(object, zero, zero, CameraMatrix(intrinsics_),
                    DistortionCoefficients(intrinsics_.distortion), image);
  std::size_t next = 0;
  for (std::size_t i = 0; i < p_in_camera.size(); ++i) {
    if (p_in_camera[i].z() > 0.0) {
      out[i] = Eigen::Vector2d(image[next].x, image[next].y);
      ++next;
    }
  }
  return out;
}

Eigen::Vector2d CameraModel::PixelFromNormalized(const Eigen::Vector2d& xy_normalized) const {
  const std::optional<Eigen::Vector2d> pixel =
      Project(Eigen::Vector3d(xy_normalized.x(), xy_normalized.y(), 1.0));
  return *pixel;  // z = 1 is always in front of the camera
}

Eigen::Vector2d CameraModel::NormalizedFromPixel(const Eigen::Vector2d& pixel) const {
  return NormalizedFromPixels({pixel})[0];
}

std::vector<Eigen::Vector2d> CameraModel::NormalizedFromPixels(
    const std::vector<Eigen::Vector2d>& pixels) const {
  std::vector<Eigen::Vector2d> normalized;
  if (pixels.empty()) {
    return normalized;
  }
  if (intrinsics_.distortion.IsZero()) {
    // OpenCV's undistortPoints without distortion: x = (u - cx) / fx as
    // (u - cx) * (1 / fx), then its identity tilt and rectification, whose
    // last "+ 0" turns -0 into +0. Its iterations start at that point and
    // stay there (zero coefficients), yet the EPS test rarely stops them:
    // the reprojection is off by rounding (1e-13 px at u ~ 500) against the
    // 1e-14 asked, so all 100 ran, a third of a synthetic loiter run's CPU
    // (docs/performance.md). The same arithmetic gives OpenCV's bits
    // (camera_model_test compares them over the image and beyond).
    const double ifx = 1.0 / intrinsics_.fx_px;
    const double ify = 1.0 / intrinsics_.fy_px;
    normalized.reserve(pixels.size());
    for (const Eigen::Vector2d& p : pixels) {
      normalized.emplace_back((p.x() - intrinsics_.cx_px) * ifx + 0.0,
                              (p.y() - intrinsics_.cy_px) * ify + 0.0);
    }
    return normalized;
  }
  std::vector<cv::Point2d> src;
  src.reserve(pixels.size());
  for (const Eigen::Vector2d& p : pixels) {
    src.emplace_back(p.x(), p.y());
  }
  std::vector<cv::Point2d> dst;
  cv::undistortPoints(src, dst, CameraMatrix(intrinsics_),
                      DistortionCoefficients(intrinsics_.distortion), cv::noArray(), cv::noArray(),
                      kUndistortCriteria);
  normalized.reserve(dst.size());
  for (const cv::Point2d& q : dst) {
    normalized.emplace_back(q.x, q.y);
  }
  return normalized;
}

Eigen::Vector3d CameraModel::RayFromPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xy = NormalizedFromPixel(pixel);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
}

std::string CameraModel::CheckInvertible() const {
  constexpr int kSteps = 8;  // a 9 x 9 grid of pixels over the image
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      pixels.emplace_back(-0.5 + intrinsics_.width_px * i / double(kSteps),
                          -0.5 + intrinsics_.height_px * j / double(kSteps));
    }
  }
  const std::vector<Eigen::Vector2d> normalized = NormalizedFromPixels(pixels);
  for (size_t n = 0; n < pixels.size(); ++n) {
    const Eigen::Vector2d& xy = normalized[n];
    const bool finite = xy.allFinite();
    const Eigen::Vector2d back = finite ? PixelFromNormalized(xy) : Eigen::Vector2d::Zero();
    if (!finite || !back.allFinite() || (back - pixels[n]).norm() > 0.01) {
      return "distortion: the lens model cannot be inverted over the image: pixel (" +
             Num(pixels[n].x()) + ", " + Num(pixels[n].y()) + ") undistorts to (" + Num(xy.x()) +
             ", " + Num(xy.y()) + "), which projects back to (" + Num(back.x()) + ", " +
             Num(back.y()) +
             "); the coefficients k1, k2, p1, p2, k3 are far from any real lens. Check the "
             "calibration (OpenCV's units: normalised image coordinates)";
    }
  }
  return "";
}

bool CameraModel::InImage(const Eigen::Vector2d& pixel, double margin_px) const {
  const double u = pixel.x();
  const double v = pixel.y();
  return u >= -0.5 + margin_px && u <= intrinsics_.width_px - 0.5 - margin_px &&
         v >= -0.5 + margin_px && v <= intrinsics_.height_px - 0.5 - margin_px;
}

}  // namespace geoloc::scenes
