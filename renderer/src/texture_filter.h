#pragma once
// The footprint filter's constants, shared by MipTexture::Sample (one
// sample) and MipTexture::SampleGrey (a packet of lanes): one definition.
#include <cstdint>
#include <cstring>

namespace geoloc::renderer::texture_filter {

constexpr int kMaxAnisotropy = 8;  // taps along the footprint's long axis, at most
// Level of detail = log2(footprint in texels) + kLodBias. A bilinear tap is a
// tent of half-width one texel; -0.5 gives the tent the variance of a box
// filter of the footprint's width (1/12 of its square), so edges are as sharp
// as pixel-area integration makes them, without aliasing.
constexpr float kLodBias = -0.5f;
// Taps closer than this to a whole number of footprint ratios round down.
constexpr float kTapSlack = 1e-3f;

// log2(x) for x > 1 to about 0.005 (exponent bits plus a quadratic in the
// mantissa): the level of detail needs no more, and std::log2 costs more
// than the texel fetches.
[[gnu::always_inline]] inline float FastLog2(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = static_cast<int>((bits >> 23) & 255u) - 127;
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  return static_cast<float>(exponent) + (-0.34484843f * m + 2.02466578f) * m - 0.67487759f;
}

}  // namespace geoloc::renderer::texture_filter
