#include "geoloc/renderer/camera.h"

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
  // Pixel centres of the window plus a one-pixel ring, for the differentials.
  std::vector<Eigen::Vector2d> pixels;
  pixels.reserve(static_cast<size_t>(fw + 2) * (fh + 2) + static_cast<size_t>(fw) * fh * spp);
  for (int y = -1; y <= fh; ++y) {
    for (int x = -1; x <= fw; ++x) {
      pixels.emplace_back(window_.x0 + x, window_.y0 + y);
    }
  }
  const size_t sample_start = pixels.size();
  if (spp > 1) {
    for (int y = 0; y < fh; ++y) {
      for (int x = 0; x < fw; ++x) {
        for (int s = 0; s < spp; ++s) {
          pixels.push_back(Eigen::Vector2d(window_.x0 + x, window_.y0 + y) + SampleOffset(s));
        }
      }
    }
  }
  const std::vector<Eigen::Vector2d> xy = model.NormalizedFromPixels(pixels);
  const auto centre = [&](int x, int y) -> const Eigen::Vector2d& {
    return xy[static_cast<size_t>(y + 1) * (fw + 2) + (x + 1)];
  };
  rays_.resize(static_cast<size_t>(fw) * fh * spp);
  const double stratum = 1.0 / n_;
  for (int y = 0; y < fh; ++y) {
    for (int x = 0; x < fw; ++x) {
      const Eigen::Vector2d d_du = 0.5 * (centre(x + 1, y) - centre(x - 1, y)) * stratum;
      const Eigen::Vector2d d_dv = 0.5 * (centre(x, y + 1) - centre(x, y - 1)) * stratum;
      for (int s = 0; s < spp; ++s) {
        const size_t i = (static_cast<size_t>(y) * fw + x) * spp + s;
        const Eigen::Vector2d& p = spp == 1 ? centre(x, y) : xy[sample_start + i];
        CameraRay& r = rays_[i];
        r.x = static_cast<float>(p.x());
        r.y = static_cast<float>(p.y());
        r.dx_du = static_cast<float>(d_du.x());
        r.dy_du = static_cast<float>(d_du.y());
        r.dx_dv = static_cast<float>(d_dv.x());
        r.dy_dv = static_cast<float>(d_dv.y());
      }
    }
  }
}

Eigen::Vector2d TabulatedCamera::SampleOffset(int sample) const {
  const int sx = sample % n_;
  const int sy = sample / n_;
  return Eigen::Vector2d((sx + 0.5) / n_ - 0.5, (sy + 0.5) / n_ - 0.5);
}

}  // namespace geoloc::renderer
