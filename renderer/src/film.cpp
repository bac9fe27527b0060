#include "geoloc/renderer/film.h"

#include <stdexcept>

#include "geoloc/renderer/image_io.h"

namespace geoloc::renderer {

Film::Film(int width, int height, int samples_per_pixel, bool grey)
    : width_(width), height_(height), spp_(samples_per_pixel), grey_(grey) {
  if (width <= 0 || height <= 0 || samples_per_pixel <= 0) {
    throw std::invalid_argument("Film: width, height and samples per pixel must be > 0");
  }
  const size_t n = static_cast<size_t>(width) * height;
  if (grey_) {
    grey_sum_.assign(n, 0.0f);
  } else {
    sum_.assign(n, Rgb());
  }
  depth_.assign(n, std::numeric_limits<float>::infinity());
  tag_.assign(n, -1);
}

void Film::MeanGreyRow(int y, float* out) const {
  const float inv = 1.0f / static_cast<float>(spp_);
  const size_t row = Index(0, y);
  if (grey_) {
    const float* sums = grey_sum_.data() + row;
    for (int x = 0; x < width_; ++x) out[x] = sums[x] * inv;
    return;
  }
  for (int x = 0; x < width_; ++x) out[x] = (sum_[row + x] * inv).Luminance();
}

void Film::WriteDepthExr(const std::string& path) const {
  WriteImageAtomically(path, width_, height_, 1, "float", depth_.data());
}

void Film::WriteTagMask(const std::string& path) const {
  std::vector<std::uint16_t> mask(tag_.size());
  for (size_t i = 0; i < tag_.size(); ++i) {
    mask[i] = static_cast<std::uint16_t>(tag_[i] < 0 ? 0 : std::min(tag_[i] + 1, 65535));
  }
  WriteImageAtomically(path, width_, height_, 1, "uint16", mask.data());
}

}  // namespace geoloc::renderer
