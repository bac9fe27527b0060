#pragma once
// The grey development's per-row kernels, eight pixels at a time: a
// counter-based draw per pixel feeds the ziggurat's rectangle test, and the
// shot plus read noise of bright pixels (mean >= kNormalFromElectrons) is one
// normal draw. What the lanes cannot finish (a draw outside its layer's
// rectangle, about 2.8%, and dark pixels, whose shot noise is an exact
// Poisson) the caller finishes with the pixel's own scalar Random (random.h,
// PixelRandom in develop.cpp).
//
// Per pixel, not per stream: the 32 bits of pixel (x, y) are
// PixelBits(row_key(y), x), a function of the image position alone, so a
// window of the image (render.region: tags) develops to the same bytes as the
// same pixels of the whole frame, wherever the window starts.
//
// Two kernels, chosen at run time: AVX2 and a portable twin that performs the
// same IEEE operations in the same order without FMA, so both give the same
// bits (as texture_lanes.cpp).
#include <cstdint>

#include "geoloc/random/random.h"

namespace geoloc::renderer::develop_lanes {

constexpr int kLanes = 8;
// Below this mean (electrons) the shot noise is drawn as an exact Poisson.
constexpr float kNormalFromElectrons = 30.0f;

// Wellons' "lowbias32" integer hash (hash-prospector: xorshift-multiply,
// bias 0.17 of a perfect hash's avalanche), a bijection of the 32-bit words.
inline std::uint32_t Mix32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

// The 32 random bits of column x of the row whose 64-bit key is `row_key`
// (drawn from the row's Random): two rounds of Mix32 keyed by the two halves,
// so distinct columns of a row get distinct words and rows are independent.
inline std::uint32_t PixelBits(std::uint64_t row_key, std::uint32_t x) {
  return Mix32(Mix32(x ^ static_cast<std::uint32_t>(row_key)) +
               static_cast<std::uint32_t>(row_key >> 32));
}

// One standard normal per pixel of columns x_first .. x_first + n - 1 of a
// row (n a multiple of kLanes): the ziggurat's rectangle test on
// PixelBits(row_key, x). Where the test fails, normal[i] holds the draw's
// uniform u in (-1, 1) (23 bits; the layer takes 7 others of the 32-bit
// draw), layer[i] its layer (0..127), and the caller finishes it with
// Random::GaussianBeyondRectangle; elsewhere layer[i] is -1.
void DrawNormals(std::uint64_t row_key, int x_first, int n, float* normal, std::int8_t* layer,
                 bool simd);

// electrons[x] = max(0, mean[x] + sqrt(mean[x] + read_variance) * normal[x])
// where mean[x] >= kNormalFromElectrons, else -1 (the caller draws the
// Poisson). n a multiple of kLanes. True when some pixel is dark (-1).
bool ShotAndReadNoise(const float* mean, const float* normal, int n, float read_variance,
                      float* electrons, bool simd);

}  // namespace geoloc::renderer::develop_lanes
