#include "geoloc/renderer/texture.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace geoloc::renderer {
namespace {

constexpr int kMaxAnisotropy = 8;  // taps along the footprint's long axis, at most
// Level of detail = log2(footprint in texels) + kLodBias. A bilinear tap is a
// tent of half-width one texel; -0.5 gives the tent the variance of a box
// filter of the footprint's width (1/12 of its square), so edges are as sharp
// as pixel-area integration makes them, without aliasing.
constexpr float kLodBias = -0.5f;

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
    : wrap_(wrap) {
  if (width <= 0 || height <= 0 || linear.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument("MipTexture: texel count does not match the size");
  }
  levels_.push_back(Level{width, height, std::move(linear)});
  while (levels_.back().width % 2 == 0 && levels_.back().height % 2 == 0) {
    const Level& fine = levels_.back();
    Level coarse;
    coarse.width = fine.width / 2;
    coarse.height = fine.height / 2;
    coarse.texels.resize(static_cast<size_t>(coarse.width) * coarse.height);
    for (int y = 0; y < coarse.height; ++y) {
      for (int x = 0; x < coarse.width; ++x) {
        const auto at = [&](int dx, int dy) {
          return fine.texels[static_cast<size_t>(2 * y + dy) * fine.width + 2 * x + dx];
        };
        coarse.texels[static_cast<size_t>(y) * coarse.width + x] =
            (at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1)) * 0.25f;
      }
    }
    levels_.push_back(std::move(coarse));
  }
}

Rgb MipTexture::Bilinear(int level_index, float u, float v) const {
  const Level& level = levels_[level_index];
  // Texel centres at (i + 0.5) / width.
  const float x = u * static_cast<float>(level.width) - 0.5f;
  const float y = v * static_cast<float>(level.height) - 0.5f;
  const float fx = std::floor(x);
  const float fy = std::floor(y);
  const float ax = x - fx;
  const float ay = y - fy;
  const int x0 = Wrap(static_cast<int>(fx), level.width, wrap_);
  const int y0 = Wrap(static_cast<int>(fy), level.height, wrap_);
  int x1 = x0 + 1, y1 = y0 + 1;
  if (x1 == level.width) x1 = wrap_ == TextureWrap::kRepeat ? 0 : x0;
  if (y1 == level.height) y1 = wrap_ == TextureWrap::kRepeat ? 0 : y0;
  if (wrap_ == TextureWrap::kClamp) {  // left of / above the first texel centre
    if (static_cast<int>(fx) < 0) x1 = x0;
    if (static_cast<int>(fy) < 0) y1 = y0;
  }
  const Rgb* row0 = &level.texels[static_cast<size_t>(y0) * level.width];
  const Rgb* row1 = &level.texels[static_cast<size_t>(y1) * level.width];
  const Rgb top = row0[x0] * (1.0f - ax) + row0[x1] * ax;
  const Rgb bottom = row1[x0] * (1.0f - ax) + row1[x1] * ax;
  return top * (1.0f - ay) + bottom * ay;
}

Rgb MipTexture::Trilinear(float lod, float u, float v) const {
  const int last = level_count() - 1;
  if (lod <= 0.0f) return Bilinear(0, u, v);
  if (lod >= static_cast<float>(last)) return Bilinear(last, u, v);
  const int fine = static_cast<int>(lod);
  const float a = lod - static_cast<float>(fine);
  return Bilinear(fine, u, v) * (1.0f - a) + Bilinear(fine + 1, u, v) * a;
}

Rgb MipTexture::Sample(float u, float v, float dudx, float dvdx, float dudy, float dvdy) const {
  // Footprint axes in level-0 texels.
  const float w = static_cast<float>(width());
  const float h = static_cast<float>(height());
  const float ax = dudx * w, ay = dvdx * h;
  const float bx = dudy * w, by = dvdy * h;
  const float la = std::sqrt(ax * ax + ay * ay);
  const float lb = std::sqrt(bx * bx + by * by);
  float major = la, minor = lb;
  float mu = dudx, mv = dvdx;  // major axis in (u, v)
  if (lb > la) {
    major = lb;
    minor = la;
    mu = dudy;
    mv = dvdy;
  }
  if (!(major > 0.0f) || !std::isfinite(major)) return Trilinear(0.0f, u, v);
  int taps = 1;
  if (minor * kMaxAnisotropy < major) {
    taps = kMaxAnisotropy;
  } else if (minor > 0.0f) {
    taps = std::max(1, static_cast<int>(std::ceil(major / minor - 1e-3f)));
  }
  const float width_texels = std::max(major / static_cast<float>(taps), minor);
  const float lod = width_texels > 1.0f ? std::log2(width_texels) + kLodBias : 0.0f;
  if (taps == 1) return Trilinear(lod, u, v);
  Rgb sum;
  const float inv = 1.0f / static_cast<float>(taps);
  for (int i = 0; i < taps; ++i) {
    const float s = (static_cast<float>(i) + 0.5f) * inv - 0.5f;
    sum += Trilinear(lod, u + s * mu, v + s * mv);
  }
  return sum * inv;
}

MipTexture LoadTexture(const std::string& path, TextureWrap wrap) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    throw std::runtime_error("cannot read the texture " + path + ": " + OIIO::geterror());
  }
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width;
  const int h = spec.height;
  const int channels = spec.nchannels;
  std::vector<float> pixels(static_cast<size_t>(w) * h * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw std::runtime_error("cannot read the texture " + path + ": " + in->geterror());
  }
  in->close();
  const bool encoded = spec.format.basetype == OIIO::TypeDesc::UINT8 ||
                       spec.format.basetype == OIIO::TypeDesc::UINT16;
  const auto lin = [&](float c) { return encoded ? SrgbToLinear(std::clamp(c, 0.0f, 1.0f)) : c; };
  std::vector<Rgb> texels(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < texels.size(); ++i) {
    const float* p = &pixels[i * channels];
    texels[i] = channels >= 3 ? Rgb(lin(p[0]), lin(p[1]), lin(p[2])) : Rgb(lin(p[0]));
  }
  return MipTexture(w, h, std::move(texels), wrap);
}

}  // namespace geoloc::renderer
