#pragma once
// Camera stage: makes the ray of each pixel sample. The one camera model is
// scenes::CameraModel; a TabulatedCamera undistorts through it once
// (CameraModel::NormalizedFromPixels, in parallel chunks) and keeps the
// table, since OpenCV's iterative undistortion is too slow per ray. It
// undistorts a grid of pixel centres (every 16th to every one, the coarsest
// whose bicubic interpolation stays within 1e-5 px of the model, checked
// at build time), interpolates the other centres, and with spp > 1 the
// sub-pixel samples too (4 x 4 Lagrange): the undistortion map is smooth, so
// they stay within 1e-5 px of the model's own undistortion (tested) at a
// fraction of the cost.
//
// Pixels follow OpenCV (docs/conventions.md): pixel (i, j) covers
// [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5] and its centre is (i, j).
// Samples: spp = n * n strata of each pixel, sample s at stratum
// (s % n, s / n), at the stratum's centre (no jitter, so the tables are fixed).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geoloc/scenes/camera_model.h"

namespace geoloc::renderer {

// Part of the image to render, in full-image pixels; width 0 = the whole image.
struct PixelWindow {
  int x0 = 0;      // first column, pixels
  int y0 = 0;      // first row, pixels
  int width = 0;   // columns, pixels (0 = the whole image)
  int height = 0;  // rows, pixels (0 = the whole image)
  // Empty when the window lies inside a width x height image.
  std::string Check(int image_width, int image_height) const;
};

// Where the camera is for one sample time.
struct CameraPose {
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // optical centre, NED metres
  Eigen::Matrix3d R_nav_from_camera = Eigen::Matrix3d::Identity();
};

// One sample's ray in the camera frame: direction (x, y, 1) (so the ray
// parameter of a hit is its camera-frame depth z), and the direction's
// change across one sample stratum (ray differentials, for texture filtering).
struct CameraRay {
  float x = 0.0f;      // undistorted normalised image x
  float y = 0.0f;      // undistorted normalised image y
  float dx_du = 0.0f;  // d(x, y) / d(pixel u), times the stratum size
  float dy_du = 0.0f;
  float dx_dv = 0.0f;  // d(x, y) / d(pixel v), times the stratum size
  float dy_dv = 0.0f;
};

class Camera {
 public:
  virtual ~Camera() = default;
  // Film size and position: the rendered window, full-image pixels.
  virtual const PixelWindow& window() const = 0;
  virtual int samples_per_pixel() const = 0;
  // The sample nearest the pixel centre (the one depth and the tag mask use).
  virtual int central_sample() const = 0;
  // Sample offset from the pixel centre, pixels, in (-0.5, 0.5)^2.
  virtual Eigen::Vector2d SampleOffset(int sample) const = 0;
  // (x, y) are film pixels: [0, window().width) x [0, window().height).
  virtual const CameraRay& Ray(int x, int y, int sample) const = 0;
  // The rays of film row y for one sample, contiguous over x (window().width).
  virtual const CameraRay* Row(int y, int sample) const = 0;
};

class TabulatedCamera final : public Camera {
 public:
  // `spp` must be a square number; `window` must lie inside the image.
  // Throws std::invalid_argument otherwise.
  TabulatedCamera(const scenes::CameraModel& model, int spp, PixelWindow window = {});

  const PixelWindow& window() const override { return window_; }
  int samples_per_pixel() const override { return spp_; }
  int central_sample() const override { return central_; }
  Eigen::Vector2d SampleOffset(int sample) const override;
  const CameraRay& Ray(int x, int y, int sample) const override { return Row(y, sample)[x]; }
  const CameraRay* Row(int y, int sample) const override {
    return &rays_[(static_cast<size_t>(sample) * window_.height + y) * window_.width];
  }
  // Spacing of the grid of pixel centres undistorted through the model
  // (1: every centre), pixels; see camera.cpp UndistortedCentres.
  int grid_step_px() const { return grid_step_px_; }

 private:
  PixelWindow window_;
  int spp_ = 1;
  int n_ = 1;
  int central_ = 0;
  int grid_step_px_ = 1;
  std::vector<CameraRay> rays_;  // (sample, row, column)
};

}  // namespace geoloc::renderer
