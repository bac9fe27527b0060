#include "geoloc/renderer/texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/input_file.h"
#include "texture_filter.h"

namespace geoloc::renderer {
namespace {

using texture_filter::FastLog2;
using texture_filter::kLodBias;
using texture_filter::kMaxAnisotropy;
using texture_filter::kTapSlack;

int Wrap(int i, int n, TextureWrap wrap) {
  if (wrap == TextureWrap::kClamp) return std::clamp(i, 0, n - 1);
  const int m = i % n;
  return m < 0 ? m + n : m;
}

}  // namespace

float SrgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

MipTexture::MipTexture(int width, int height, std::vector<Rgb> linear, TextureWrap wrap)
    : wrap_(wrap), channels_(3) {
  if (width <= 0 || height <= 0 || linear.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument("MipTexture: texel count does not match the size");
  }
  Level base;
  base.width = width;
  base.height = height;
  texels_.resize(3 * linear.size());
  for (size_t i = 0; i < linear.size(); ++i) {
    texels_[3 * i] = linear[i].r;
    texels_[3 * i + 1] = linear[i].g;
    texels_[3 * i + 2] = linear[i].b;
  }
  levels_.push_back(base);
  BuildChain();
}

MipTexture::MipTexture(int width, int height, std::vector<float> grey, TextureWrap wrap)
    : wrap_(wrap), channels_(1) {
  if (width <= 0 || height <= 0 || grey.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument("MipTexture: texel count does not match the size");
  }
  Level base;
  base.width = width;
  base.height = height;
  texels_ = std::move(grey);
  levels_.push_back(base);
  BuildChain();
}

MipTexture MipTexture::GreyScaled(const Rgb& factor) const {
  const Level& base = levels_[0];
  const size_t n = static_cast<size_t>(base.width) * base.height;
  std::vector<float> grey(n);
  for (size_t i = 0; i < n; ++i) {
    const float* t = &texels_[i * channels_];
    grey[i] = channels_ == 1 ? (Rgb(t[0]) * factor).Luminance()
                             : (Rgb(t[0], t[1], t[2]) * factor).Luminance();
  }
  return MipTexture(base.width, base.height, std::move(grey), wrap_);
}

void MipTexture::BuildChain() {
  const int c = channels_;
  while (levels_.back().width % 2 == 0 && levels_.back().height % 2 == 0) {
    const Level fine = levels_.back();
    Level coarse;
    coarse.width = fine.width / 2;
    coarse.height = fine.height / 2;
    coarse.offset = texels_.size();
    texels_.resize(coarse.offset + static_cast<size_t>(coarse.width) * coarse.height * c);
    const float* in = texels_.data() + fine.offset;
    float* out = texels_.data() + coarse.offset;
    for (int y = 0; y < coarse.height; ++y) {
      for (int x = 0; x < coarse.width; ++x) {
        const auto at = [&](int dx, int dy, int k) {
          return in[(static_cast<size_t>(2 * y + dy) * fine.width + 2 * x + dx) * c + k];
        };
        for (int k = 0; k < c; ++k) {
          out[(static_cast<size_t>(y) * coarse.width + x) * c + k] =
              (at(0, 0, k) + at(1, 0, k) + at(0, 1, k) + at(1, 1, k)) * 0.25f;
        }
      }
    }
    levels_.push_back(coarse);
  }
  for (Level& level : levels_) {
    level.fwidth = static_cast<float>(level.width);
    level.fheight = static_cast<float>(level.height);
    level.pow2 = (level.width & (level.width - 1)) == 0 && (level.height & (level.height - 1)) == 0;
  }
  if (c != 1) return;
  lane_levels_.count = std::min(level_count(), detail::TextureLevelTable::kMaxLevels);
  size_t padded = 0;  // the padded copy's floats, more than texels_ holds
  for (int k = 0; k < lane_levels_.count; ++k) {
    const Level& level = levels_[k];
    lane_levels_.fwidth[k] = level.fwidth;
    lane_levels_.fheight[k] = level.fheight;
    lane_levels_.width[k] = level.width;
    lane_levels_.height[k] = level.height;
    lane_levels_.offset[k] = static_cast<int>(level.offset);
    // The AVX2 kernel computes the sizes as width >> k (texture_lanes.cpp).
    if (level.width != levels_[0].width >> k || level.height != levels_[0].height >> k) {
      throw std::logic_error("MipTexture: the mip chain must halve exactly");
    }
    padded += static_cast<size_t>(level.width + 2) * level.height;
  }
  // Both copies are indexed with ints.
  if (padded > static_cast<size_t>(INT32_MAX)) {
    throw std::length_error("MipTexture: a one-channel texture of more than 2^31 texels");
  }
  // The AVX2 kernel looks level offsets up in two registers of 8; more than
  // 16 levels would take 2^32 texels, which the check above refuses.
  if (lane_levels_.count > 16) {
    throw std::logic_error("MipTexture: more than 16 mip levels in a one-channel texture");
  }
  lane_pairs_.assign(padded, 0.0f);
  size_t at = 0;
  const bool repeat = wrap_ == TextureWrap::kRepeat;
  for (int k = 0; k < lane_levels_.count; ++k) {
    const Level& level = levels_[k];
    lane_levels_.pair_offset[k] = static_cast<int>(at);
    const float* in = LevelTexels(k);
    for (int y = 0; y < level.height; ++y) {
      const float* row = in + static_cast<size_t>(y) * level.width;
      float* out = lane_pairs_.data() + at;
      out[0] = repeat ? row[level.width - 1] : row[0];
      std::copy(row, row + level.width, out + 1);
      out[level.width + 1] = repeat ? row[0] : row[level.width - 1];
      at += static_cast<size_t>(level.width) + 2;
    }
  }
}

template <int kChannels>
[[gnu::always_inline]] inline void MipTexture::BilinearInto(int level_index, float u, float v,
                                                            float weight, float* out) const {
  const Level& level = levels_[level_index];
  // Texel centres at (i + 0.5) / width.
  const float x = u * level.fwidth - 0.5f;
  const float y = v * level.fheight - 0.5f;
  int ix = static_cast<int>(x);
  int iy = static_cast<int>(y);
  if (static_cast<float>(ix) > x) --ix;  // floor
  if (static_cast<float>(iy) > y) --iy;
  const float ax = x - static_cast<float>(ix);
  const float ay = y - static_cast<float>(iy);
  const int w = level.width;
  const int h = level.height;
  int x0, x1, y0, y1;
  if (wrap_ == TextureWrap::kClamp) {  // left of / above the first texel centre: one texel
    x0 = std::clamp(ix, 0, w - 1);
    x1 = std::clamp(ix + 1, 0, w - 1);
    y0 = std::clamp(iy, 0, h - 1);
    y1 = std::clamp(iy + 1, 0, h - 1);
  } else if (level.pow2) {
    x0 = ix & (w - 1);
    x1 = (ix + 1) & (w - 1);
    y0 = iy & (h - 1);
    y1 = (iy + 1) & (h - 1);
  } else {
    x0 = Wrap(ix, w, wrap_);
    y0 = Wrap(iy, h, wrap_);
    x1 = x0 + 1 == w ? 0 : x0 + 1;
    y1 = y0 + 1 == h ? 0 : y0 + 1;
  }
  const float* texels = LevelTexels(level_index);
  const float* row0 = texels + static_cast<size_t>(y0) * w * kChannels;
  const float* row1 = texels + static_cast<size_t>(y1) * w * kChannels;
  const float w00 = (1.0f - ax) * (1.0f - ay) * weight;
  const float w10 = ax * (1.0f - ay) * weight;
  const float w01 = (1.0f - ax) * ay * weight;
  const float w11 = ax * ay * weight;
  for (int c = 0; c < kChannels; ++c) {
    out[c] += w00 * row0[x0 * kChannels + c] + w10 * row0[x1 * kChannels + c] +
              w01 * row1[x0 * kChannels + c] + w11 * row1[x1 * kChannels + c];
  }
}

Rgb MipTexture::Bilinear(int level_index, float u, float v) const {
  float out[3] = {0.0f, 0.0f, 0.0f};
  if (channels_ == 1) {
    BilinearInto<1>(level_index, u, v, 1.0f, out);
    return Rgb(out[0]);
  }
  BilinearInto<3>(level_index, u, v, 1.0f, out);
  return Rgb(out[0], out[1], out[2]);
}

Rgb MipTexture::Sample(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const {
  return channels_ == 1 ? SampleImpl<1>(u, v, dudx, dvdx, dudy, dvdy)
                        : SampleImpl<3>(u, v, dudx, dvdx, dudy, dvdy);
}

template <int kChannels>
Rgb MipTexture::SampleImpl(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const {
  float out[3] = {0.0f, 0.0f, 0.0f};
  const auto result = [&] { return kChannels == 1 ? Rgb(out[0]) : Rgb(out[0], out[1], out[2]); };
  // Footprint axes in level-0 texels.
  const float w = levels_[0].fwidth;
  const float h = levels_[0].fheight;
  const float ax = dudx * w, ay = dvdx * h;
  const float bx = dudy * w, by = dvdy * h;
  const float la2 = ax * ax + ay * ay;
  const float lb2 = bx * bx + by * by;
  float major2 = la2, minor2 = lb2;
  float mu = dudx, mv = dvdx;  // major axis in (u, v)
  if (lb2 > la2) {
    major2 = lb2;
    minor2 = la2;
    mu = dudy;
    mv = dvdy;
  }
  if (!(major2 > 0.0f) || !std::isfinite(major2) || !(minor2 >= 0.0f)) {
    BilinearInto<kChannels>(0, u, v, 1.0f, out);
    return result();
  }
  const float major = std::sqrt(major2);
  const float minor = std::sqrt(minor2);
  int taps = 1;
  if (minor * kMaxAnisotropy < major) {
    taps = kMaxAnisotropy;
  } else if (minor > 0.0f) {
    taps = std::max(1, static_cast<int>(std::ceil(major / minor - kTapSlack)));
  }
  static constexpr float kInvTaps[kMaxAnisotropy + 1] = {
      1.0f, 1.0f, 1.0f / 2, 1.0f / 3, 1.0f / 4, 1.0f / 5, 1.0f / 6, 1.0f / 7, 1.0f / 8};
  const float inv = kInvTaps[taps];
  const float width_texels = std::max(major * inv, minor);
  const float lod = width_texels > 1.0f ? FastLog2(width_texels) + kLodBias : 0.0f;
  // Trilinear: the two levels around lod (one at either end of the chain).
  const int last = level_count() - 1;
  int fine = 0, coarse = 0;
  float a = 0.0f;
  if (lod >= static_cast<float>(last)) {
    fine = coarse = last;
  } else if (lod > 0.0f) {
    fine = static_cast<int>(lod);
    coarse = fine + 1;
    a = lod - static_cast<float>(fine);
  }
  const float w_fine = (1.0f - a) * inv;
  const float w_coarse = a * inv;
  for (int i = 0; i < taps; ++i) {
    const float s = taps == 1 ? 0.0f : (static_cast<float>(i) + 0.5f) * inv - 0.5f;
    const float tu = u + s * mu;
    const float tv = v + s * mv;
    BilinearInto<kChannels>(fine, tu, tv, w_fine, out);
    if (w_coarse > 0.0f) BilinearInto<kChannels>(coarse, tu, tv, w_coarse, out);
  }
  return result();
}

MipTexture LoadTexture(const std::string& path, TextureWrap wrap) {
  // Refuses a FIFO or device (which would hang OpenImageIO) and huge files.
  scenes::CheckInputFile(path, scenes::kMaxImageFileBytes, "texture");
  CheckImageFormat(path, "texture");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw scenes::InputError(path + ": cannot read the texture: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  // The header alone, before anything is allocated or decoded: a small
  // compressed file can claim gigapixels.
  const size_t values =
      CheckImageHeader(path + " (texture)", spec.width, spec.height, spec.depth, spec.nchannels);
  const int w = spec.width;
  const int h = spec.height;
  const int channels = spec.nchannels;
  std::vector<float> pixels(values);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw scenes::InputError(path + ": cannot decode the texture: " + in->geterror());
  }
  in->close();
  const bool encoded = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                       spec.format.basetype == OIIO::TypeDesc::UINT16;
  const auto lin = [&](float c) { return encoded ? SrgbToLinear(std::clamp(c, 0.0f, 1.0f)) : c; };
  std::vector<Rgb> texels(values / channels);
  for (size_t i = 0; i < texels.size(); ++i) {
    const float* p = &pixels[i * channels];
    texels[i] = channels >= 3 ? Rgb(lin(p[0]), lin(p[1]), lin(p[2])) : Rgb(lin(p[0]));
  }
  return MipTexture(w, h, std::move(texels), wrap);
}

}  // namespace geoloc::renderer
