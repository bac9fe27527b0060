#pragma once
// Film stage: accumulates the samples of each pixel (linear radiance, the
// central sample's depth and tag) and writes them. It does not shade and
// does not develop (develop.h turns a film into 8-bit pixels).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "geoloc/renderer/texture.h"

namespace geoloc::renderer {

class Film {
 public:
  Film() = default;  // empty
  // `grey`: one channel is kept (the radiance's r; for grey renders, whose
  // radiance has r = g = b), a third of the memory traffic.
  Film(int width, int height, int samples_per_pixel, bool grey = false);

  int width() const { return width_; }
  int height() const { return height_; }
  int samples_per_pixel() const { return spp_; }
  bool grey() const { return grey_; }

  void Add(int x, int y, const Rgb& radiance) {
    if (grey_) {
      grey_sum_[Index(x, y)] += radiance.r;
    } else {
      sum_[Index(x, y)] += radiance;
    }
  }
  // Depth (camera-frame z, metres; +inf for sky) and tag (index into
  // World::tags(), -1 = none) of the pixel's central sample.
  void SetCentral(int x, int y, float depth_m, int tag_index) {
    depth_[Index(x, y)] = depth_m;
    tag_[Index(x, y)] = tag_index;
  }

  // Mean linear radiance of the pixel's samples.
  Rgb Mean(int x, int y) const {
    const float inv = 1.0f / static_cast<float>(spp_);
    return grey_ ? Rgb(grey_sum_[Index(x, y)] * inv) : sum_[Index(x, y)] * inv;
  }
  // Mean grey radiance of row y into out[0, width): the grey channel of a
  // grey film, the luminance of an RGB one (as Mean(x, y) and Luminance()).
  void MeanGreyRow(int y, float* out) const;
  float Depth(int x, int y) const { return depth_[Index(x, y)]; }
  int Tag(int x, int y) const { return tag_[Index(x, y)]; }

  // Every pixel of `other` (same samples per pixel and channels) into this
  // film at (x0, y0): its sums, depth and tag. Throws std::invalid_argument
  // when it does not fit.
  void CopyFrom(const Film& other, int x0, int y0);

  // Float EXR of the depth, metres (+inf where the ray met no geometry).
  void WriteDepthExr(const std::string& path) const;
  // 16-bit grey PNG: 1 + tag index under the central sample, 0 = no tag.
  void WriteTagMask(const std::string& path) const;

 private:
  size_t Index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  int width_ = 0;
  int height_ = 0;
  int spp_ = 1;
  bool grey_ = false;
  std::vector<Rgb> sum_;         // RGB films
  std::vector<float> grey_sum_;  // grey films
  std::vector<float> depth_;
  std::vector<int> tag_;
};

}  // namespace geoloc::renderer
