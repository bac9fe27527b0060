#include "geoloc/renderer/camera.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geoloc::renderer {

std::string PixelWindow::Check(int image_width, int image_height) const {
  if (width == 0 && height == 0 && x0 == 0 && y0 == 0) return "";
  if (width <= 0 || height <= 0) return "window width and height must be > 0";
  if (x0 < 0 || y0 < 0 || x0 + width > image_width || y0 + height > image_height) {
    return "window [" + std::to_string(x0) + ", " + std::to_string(x0 + width) + ") x [" +
           std::to_string(y0) + ", " + std::to_string(y0 + height) + ") is not inside the " +
           std::to_string(image_width) + " x " + std::to_string(image_height) + " image";
  }
  return "";
}

namespace {

// 4-point Lagrange weights at t in [0, 1] for the nodes -1, 0, 1, 2.
void Lagrange4(double t, double* w) {
  w[0] = -t * (t - 1.0) * (t - 2.0) / 6.0;
  w[1] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0;
  w[2] = -(t + 1.0) * t * (t - 2.0) / 2.0;
  w[3] = (t + 1.0) * t * (t - 1.0) / 6.0;
}

// Undistorts the pixel positions in parallel chunks (one
// NormalizedFromPixels call each; every point is independent, so the result
// does not depend on the chunking).
std::vector<Eigen::Vector2d> UndistortAll(const scenes::CameraModel& model,
                                          const std::vector<Eigen::Vector2d>& pixels) {
  std::vector<Eigen::Vector2d> out(pixels.size());
  constexpr size_t kChunk = 4096;
  tbb::parallel_for(size_t{0}, (pixels.size() + kChunk - 1) / kChunk, [&](size_t c) {
    const size_t begin = c * kChunk, end = std::min(pixels.size(), begin + kChunk);
    const std::vector<Eigen::Vector2d> part = model.NormalizedFromPixels(
        std::vector<Eigen::Vector2d>(pixels.begin() + begin, pixels.begin() + end));
    std::copy(part.begin(), part.end(), out.begin() + begin);
  });
  return out;
}

// The undistorted centres of the w x h pixels from (x0, y0), row-major.
// OpenCV's iterative undistortion costs about half a microsecond a point, so
// only the nodes of a grid `step` pixels apart are undistorted and the
// centres between them are bicubic (4 x 4 Lagrange) interpolations: the map
// is smooth, and its fourth derivative over a pixel shrinks as f^-4. The
// step is the coarsest of 16, 8, 4, 2 whose interpolation, checked against
// the model at cell centres (every cell of the two outermost rings, where
// distortion bends the map most, and every fourth inside), stays within
// kCentreTolerancePx; else every centre is undistorted (step 1).
constexpr double kCentreTolerancePx = 1e-5;

std::vector<Eigen::Vector2d> UndistortedCentres(const scenes::CameraModel& model, int x0, int y0,
                                                int w, int h, int* step_used) {
  const double f = std::max(model.intrinsics().fx_px, model.intrinsics().fy_px);
  const double tolerance = kCentreTolerancePx / f;  // normalised units
  for (int step = 16; step >= 2; step /= 2) {
    // Nodes k = -1 .. cells + 1 along each axis, at pixel x0 + k * step.
    const int cx = (w - 1) / step + 1, cy = (h - 1) / step + 1;  // cells
    const int nx = cx + 3, ny = cy + 3;
    std::vector<Eigen::Vector2d> node_px;
    node_px.reserve(static_cast<size_t>(nx) * ny);
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) node_px.emplace_back(x0 + (i - 1) * step, y0 + (j - 1) * step);
    }
    const std::vector<Eigen::Vector2d> nodes = UndistortAll(model, node_px);
    const auto node = [&](int i, int j) -> const Eigen::Vector2d& {
      return nodes[static_cast<size_t>(j + 1) * nx + (i + 1)];
    };
    // The map at pixel offset (px, py) from (x0, y0), px, py >= 0.
    const auto interpolate = [&](double px, double py) {
      const int i = std::min(static_cast<int>(px / step), cx - 1);
      const int j = std::min(static_cast<int>(py / step), cy - 1);
      double wx[4], wy[4];
      Lagrange4(px / step - i, wx);
      Lagrange4(py / step - j, wy);
      Eigen::Vector2d p = Eigen::Vector2d::Zero();
      for (int b = 0; b < 4; ++b) {
        Eigen::Vector2d row = Eigen::Vector2d::Zero();
        for (int a = 0; a < 4; ++a) row += wx[a] * node(i - 1 + a, j - 1 + b);
        p += wy[b] * row;
      }
      return p;
    };
    std::vector<Eigen::Vector2d> check_px, check_at;
    for (int j = 0; j < cy; ++j) {
      for (int i = 0; i < cx; ++i) {
        const bool outer = i < 2 || j < 2 || i >= cx - 2 || j >= cy - 2;
        if (!outer && (i % 4 != 0 || j % 4 != 0)) continue;
        const double px = std::min((i + 0.5) * step, w - 1.0);
        const double py = std::min((j + 0.5) * step, h - 1.0);
        check_at.emplace_back(px, py);
        check_px.emplace_back(x0 + px, y0 + py);
      }
    }
    const std::vector<Eigen::Vector2d> truth = UndistortAll(model, check_px);
    double worst = 0.0;
    for (size_t k = 0; k < truth.size(); ++k) {
      const Eigen::Vector2d d = interpolate(check_at[k].x(), check_at[k].y()) - truth[k];
      worst = std::max(worst, d.allFinite() ? d.cwiseAbs().maxCoeff() : 1e300);
    }
    if (!(worst <= tolerance)) continue;
    std::vector<Eigen::Vector2d> out(static_cast<size_t>(w) * h);
    tbb::parallel_for(0, h, [&](int y) {
      for (int x = 0; x < w; ++x) out[static_cast<size_t>(y) * w + x] = interpolate(x, y);
    });
    *step_used = step;
    return out;
  }
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) pixels.emplace_back(x0 + x, y0 + y);
  }
  *step_used = 1;
  return UndistortAll(model, pixels);
}

}  // namespace

TabulatedCamera::TabulatedCamera(const scenes::CameraModel& model, int spp, PixelWindow window)
    : window_(window), spp_(spp) {
  const int w = model.intrinsics().width_px;
  const int h = model.intrinsics().height_px;
  if (const std::string bad = window_.Check(w, h); !bad.empty()) {
    throw std::invalid_argument(bad);
  }
  if (window_.width == 0) window_ = PixelWindow{0, 0, w, h};
  n_ = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
  if (spp < 1 || n_ * n_ != spp) {
    throw std::invalid_argument("samples per pixel must be a square number (got " +
                                std::to_string(spp) + ")");
  }
  // Nearest the centre: the middle stratum (n odd) or the first of the middle four.
  central_ = ((n_ - 1) / 2) * n_ + (n_ - 1) / 2;

  const int fw = window_.width;
  const int fh = window_.height;
  // Pixel centres of the window plus a ring of kRing pixels (differentials
  // and the cubic interpolation's stencil), from UndistortedCentres.
  constexpr int kRing = 2;
  const int gw = fw + 2 * kRing;
  const int gh = fh + 2 * kRing;
  const std::vector<Eigen::Vector2d> xy =
      UndistortedCentres(model, window_.x0 - kRing, window_.y0 - kRing, gw, gh, &grid_step_px_);
  const auto centre = [&](int x, int y) -> const Eigen::Vector2d& {
    return xy[static_cast<size_t>(y + kRing) * gw + (x + kRing)];
  };
  // Per sample: the 4-point Lagrange weights (nodes -1, 0, 1, 2 around the
  // pixel at or left of / above the sample) along x and y.
  struct Stencil {
    int base_x = 0, base_y = 0;  // the stencil's node 0, relative to the pixel
    double wx[4] = {}, wy[4] = {};
  };
  std::vector<Stencil> stencils(spp);
  for (int s = 0; s < spp; ++s) {
    const Eigen::Vector2d o = SampleOffset(s);
    Stencil& st = stencils[s];
    st.base_x = o.x() < 0.0 ? -1 : 0;
    st.base_y = o.y() < 0.0 ? -1 : 0;
    Lagrange4(o.x() - st.base_x, st.wx);
    Lagrange4(o.y() - st.base_y, st.wy);
  }
  rays_.resize(static_cast<size_t>(fw) * fh * spp);
  const double stratum = 1.0 / n_;
  tbb::parallel_for(tbb::blocked_range<int>(0, fh, 16), [&](const tbb::blocked_range<int>& r) {
    for (int y = r.begin(); y < r.end(); ++y) {
      for (int x = 0; x < fw; ++x) {
        const Eigen::Vector2d d_du = 0.5 * (centre(x + 1, y) - centre(x - 1, y)) * stratum;
        const Eigen::Vector2d d_dv = 0.5 * (centre(x, y + 1) - centre(x, y - 1)) * stratum;
        for (int s = 0; s < spp; ++s) {
          Eigen::Vector2d p = centre(x, y);
          if (spp > 1) {
            const Stencil& st = stencils[s];
            p.setZero();
            for (int j = 0; j < 4; ++j) {
              Eigen::Vector2d row = Eigen::Vector2d::Zero();
              for (int i = 0; i < 4; ++i) {
                row += st.wx[i] * centre(x + st.base_x - 1 + i, y + st.base_y - 1 + j);
              }
              p += st.wy[j] * row;
            }
          }
          CameraRay& ray = rays_[(static_cast<size_t>(s) * fh + y) * fw + x];
          ray.x = static_cast<float>(p.x());
          ray.y = static_cast<float>(p.y());
          ray.dx_du = static_cast<float>(d_du.x());
          ray.dy_du = static_cast<float>(d_du.y());
          ray.dx_dv = static_cast<float>(d_dv.x());
          ray.dy_dv = static_cast<float>(d_dv.y());
        }
      }
    }
  });
}

Eigen::Vector2d TabulatedCamera::SampleOffset(int sample) const {
  const int sx = sample % n_;
  const int sy = sample / n_;
  return Eigen::Vector2d((sx + 0.5) / n_ - 0.5, (sy + 0.5) / n_ - 0.5);
}

}  // namespace geoloc::renderer
