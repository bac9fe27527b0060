#pragma once
// The one camera model of Geoloc: pinhole intrinsics plus OpenCV's
// distortion (k1, k2, p1, p2, k3). The renderer makes rays from it; the
// synthetic mode projects with it; the harness undistorts detections with it
// before handing normalised bearings to the estimator.
//
// Pixel convention (docs/conventions.md): OpenCV's. The centre of the
// top-left pixel is (0, 0); the image spans [-0.5, width - 0.5] x
// [-0.5, height - 0.5]. AprilTag reports centres at (i + 0.5, j + 0.5), so its
// detections are shifted by -0.5 px before they meet this model.
//
// Camera frame: x right, y down, z along the optical axis (OpenCV).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace geoloc::scenes {

struct Distortion {
  double k1 = 0.0;  // radial, unitless (OpenCV order k1, k2, p1, p2, k3)
  double k2 = 0.0;  // radial, unitless
  double p1 = 0.0;  // tangential, unitless
  double p2 = 0.0;  // tangential, unitless
  double k3 = 0.0;  // radial, unitless
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

// Largest image the testbed renders or reads: pixels a side, pixels in all.
inline constexpr int kMaxImageSidePx = 16384;
inline constexpr long long kMaxImagePixels = 1ll << 26;

struct CameraIntrinsics {
  int width_px = 0;    // image width, pixels
  int height_px = 0;   // image height, pixels
  double fx_px = 0.0;  // focal length along x, pixels
  double fy_px = 0.0;  // focal length along y, pixels
  double cx_px = 0.0;  // principal point x, pixels (OpenCV convention)
  double cy_px = 0.0;  // principal point y, pixels (OpenCV convention)
  Distortion distortion;

  // Empty when valid; otherwise what is wrong and how to fix it.
  std::string Check() const;

  // Square pixels, principal point at the image centre, the full field of
  // view `fov_deg` spanning the width (horizontal) or the height (vertical).
  static CameraIntrinsics FromFieldOfView(int width_px, int height_px, double fov_deg,
                                          bool fov_is_horizontal);
};

class CameraModel {
 public:
  // Throws std::invalid_argument with Check()'s message when invalid.
  explicit CameraModel(const CameraIntrinsics& intrinsics);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // Point in the camera frame -> distorted pixel. Empty when the point is not
  // in front of the camera (z <= 0).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_camera) const;
  // The same for many points at once: one OpenCV call, whose per-call set-up
  // (matrix conversions) would dominate a synthetic run if made per point.
  // OpenCV projects each point alone, so each pixel is the one
  // Project gives, bit for bit.
  std::vector<std::optional<Eigen::Vector2d>> ProjectAll(
      const std::vector<Eigen::Vector3d>& p_in_camera) const;

  // Undistorted normalised image coordinates (x/z, y/z) -> distorted pixel.
  Eigen::Vector2d PixelFromNormalized(const Eigen::Vector2d& xy_normalized) const;

  // Distorted pixel -> undistorted normalised image coordinates (x/z, y/z),
  // by OpenCV's iterative undistortion run to convergence.
  Eigen::Vector2d NormalizedFromPixel(const Eigen::Vector2d& pixel) const;
  // The same for many pixels at once (one OpenCV call; what the renderer and
  // CollectObservations use). Each point is undistorted alone, so each
  // result is NormalizedFromPixel's, bit for bit.
  std::vector<Eigen::Vector2d> NormalizedFromPixels(
      const std::vector<Eigen::Vector2d>& pixels) const;

  // Distorted pixel -> unit ray direction in the camera frame.
  Eigen::Vector3d RayFromPixel(const Eigen::Vector2d& pixel) const;

  // "" when the lens model can be inverted over the whole image: every pixel
  // of a grid over it (border and corners included) undistorts to a finite
  // ray that projects back to within 0.01 px. Otherwise a message naming the
  // first pixel that fails: coefficients such as k1 = 1e300 describe no lens.
  std::string CheckInvertible() const;

  // Whether a pixel lies inside the image, `margin_px` away from its border.
  bool InImage(const Eigen::Vector2d& pixel, double margin_px = 0.0) const;

 private:
  CameraIntrinsics intrinsics_;
};

}  // namespace geoloc::scenes
