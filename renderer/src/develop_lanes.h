#pragma once
// The grey development's per-row kernels, eight pixels at a time: eight
// xoshiro128** streams feed the ziggurat's rectangle test, and the shot plus
// read noise of bright pixels (mean >= kNormalFromElectrons) is one normal
// draw. What the lanes cannot finish (a draw outside its layer's rectangle,
// about 2.8%, and dark pixels, whose shot noise is an exact Poisson) the
// caller finishes with a scalar Random (random.h), in pixel order.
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

// Eight xoshiro128** streams, lane l's state in s[0..3][l], seeded from
// `seeder` (which then goes on as the row's scalar generator).
struct LaneStreams {
  alignas(32) std::uint32_t s[4][kLanes];
  explicit LaneStreams(Random& seeder);
};

// One standard normal per pixel of a row of `n` pixels (n a multiple of
// kLanes; pixel x is lane x % 8, draw x / 8). Where the ziggurat's
// rectangle test fails, normal[x] holds the draw's uniform u in (-1, 1)
// (23 bits; the layer takes 7 others of the 32-bit draw),
// layer[x] its layer (0..127), and the caller finishes it with
// Random::GaussianBeyondRectangle; elsewhere layer[x] is -1.
void DrawNormals(LaneStreams& streams, int n, float* normal, std::int8_t* layer, bool simd);

// electrons[x] = max(0, mean[x] + sqrt(mean[x] + read_variance) * normal[x])
// where mean[x] >= kNormalFromElectrons, else -1 (the caller draws the
// Poisson). n a multiple of kLanes. True when some pixel is dark (-1).
bool ShotAndReadNoise(const float* mean, const float* normal, int n, float read_variance,
                      float* electrons, bool simd);

}  // namespace geoloc::renderer::develop_lanes
