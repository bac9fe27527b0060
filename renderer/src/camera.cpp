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
  // and the cubic interpolation's stencil), undistorted in parallel chunks
  // of rows (one NormalizedFromPixels call each; every point is independent,
  // so the table does not depend on the chunking).
  constexpr int kRing = 2;
  const int gw = fw + 2 * kRing;
  const int gh = fh + 2 * kRing;
  std::vector<Eigen::Vector2d> xy(static_cast<size_t>(gw) * gh);
  tbb::parallel_for(tbb::blocked_range<int>(0, gh, 16), [&](const tbb::blocked_range<int>& r) {
    std::vector<Eigen::Vector2d> pixels;
    pixels.reserve(static_cast<size_t>(r.size()) * gw);
    for (int gy = r.begin(); gy < r.end(); ++gy) {
      for (int gx = 0; gx < gw; ++gx) {
        pixels.emplace_back(window_.x0 + gx - kRing, window_.y0 + gy - kRing);
      }
    }
    const std::vector<Eigen::Vector2d> out = model.NormalizedFromPixels(pixels);
    std::copy(out.begin(), out.end(), xy.begin() + static_cast<std::ptrdiff_t>(r.begin()) * gw);
  });
  const auto centre = [&](int x, int y) -> const Eigen::Vector2d& {
    return xy[static_cast<size_t>(y + kRing) * gw + (x + kRing)];
  };
  // Per sample: the 4-point Lagrange weights (nodes -1, 0, 1, 2 around the
  // pixel at or left of / above the sample) along x and y.
  struct Stencil {
    int base_x = 0, base_y = 0;  // the stencil's node 0, relative to the pixel
    double wx[4] = {}, wy[4] = {};
  };
  const auto lagrange = [](double t, double* w) {
    w[0] = -t * (t - 1.0) * (t - 2.0) / 6.0;
    w[1] = (t + 1.0) * (t - 1.0) * (t - 2.0) / 2.0;
    w[2] = -(t + 1.0) * t * (t - 2.0) / 2.0;
    w[3] = (t + 1.0) * t * (t - 1.0) / 6.0;
  };
  std::vector<Stencil> stencils(spp);
  for (int s = 0; s < spp; ++s) {
    const Eigen::Vector2d o = SampleOffset(s);
    Stencil& st = stencils[s];
    st.base_x = o.x() < 0.0 ? -1 : 0;
    st.base_y = o.y() < 0.0 ? -1 : 0;
    lagrange(o.x() - st.base_x, st.wx);
    lagrange(o.y() - st.base_y, st.wy);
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
