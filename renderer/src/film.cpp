#include "geoloc/renderer/film.h"

#include <algorithm>
#include <stdexcept>
#include <string>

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

void Film::CopyFrom(const Film& other, int x0, int y0) {
  if (other.spp_ != spp_ || other.grey_ != grey_ || x0 < 0 || y0 < 0 ||
      x0 + other.width_ > width_ || y0 + other.height_ > height_) {
    throw std::invalid_argument("Film::CopyFrom: the film does not fit at (" + std::to_string(x0) +
                                ", " + std::to_string(y0) + ")");
  }
  for (int y = 0; y < other.height_; ++y) {
    const size_t from = other.Index(0, y), to = Index(x0, y0 + y);
    const auto n = static_cast<std::ptrdiff_t>(other.width_);
    if (grey_) {
      std::copy_n(other.grey_sum_.begin() + static_cast<std::ptrdiff_t>(from), n,
                  grey_sum_.begin() + static_cast<std::ptrdiff_t>(to));
    } else {
      std::copy_n(other.sum_.begin() + static_cast<std::ptrdiff_t>(from), n,
                  sum_.begin() + static_cast<std::ptrdiff_t>(to));
    }
    std::copy_n(other.depth_.begin() + static_cast<std::ptrdiff_t>(from), n,
                depth_.begin() + static_cast<std::ptrdiff_t>(to));
    std::copy_n(other.tag_.begin() + static_cast<std::ptrdiff_t>(from), n,
                tag_.begin() + static_cast<std::ptrdiff_t>(to));
  }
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
