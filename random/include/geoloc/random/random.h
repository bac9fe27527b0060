#pragma once
// The one generator for every simulated noise draw in Geoloc: the renderer's
// sensor (shot and read noise) and the harness's sensor simulator (GPS, baro,
// AHRS and pixel noise). xoshiro256** (Blackman and Vigna 2018), its state
// seeded by SplitMix64 from a tuple of three 64-bit keys, with the draws the
// callers need. Unlike the std distributions, whose sequences each standard
// library implements its own way, its sequence is fixed by this code alone:
// the same keys give the same numbers with any compiler and library
// (docs/conventions.md, "Random numbers").
//
// Keys. Each caller names one stream by a key tuple, never by a thread:
//   renderer sensor: (render seed, frame index, image row);
//   harness:         (Monte Carlo seed, run index, stream), its stream keys
//                    >= 2^32 (harness/sensor_simulator.h), which no image row
//                    reaches, so that no harness stream replays a sensor row.
#include <cmath>
#include <cstdint>

namespace geoloc {

class Random {
 public:
  Random(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
    std::uint64_t x = Mix(Mix(Mix(0x6A09E667F3BCC909ull ^ a) ^ b) ^ c);
    for (std::uint64_t& s : s_) {
      x += 0x9E3779B97F4A7C15ull;
      s = Mix(x);
    }
  }

  std::uint64_t Next() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  // Uniform in (0, 1).
  double Uniform() {
    return (static_cast<double>(Next() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }

  // Standard normal by the ziggurat method (Marsaglia and Tsang 2000, in
  // Doornik's 2005 ZIGNOR form: 128 layers, the layer from 7 bits of the
  // draw and the uniform from 53 others, so the two are independent). Exact
  // in distribution; about 99% of draws cost one table look-up, where
  // Box-Muller pays a log, a square root and a sine or cosine.
  double Gaussian() {
    const Ziggurat& z = Ziggurat::Get();
    const std::uint64_t bits = Next();
    const int i = static_cast<int>(bits & 127u);
    const double u = 2.0 * ((static_cast<double>(bits >> 11) + 0.5) * 0x1p-53) - 1.0;  // (-1, 1)
    if (std::fabs(u) < z.ratio[i]) return u * z.x[i];  // inside the layer's rectangle
    return GaussianBeyondRectangle(i, u);
  }

  // The rest of one ziggurat draw whose uniform `u` in (-1, 1) fell outside
  // layer `layer`'s rectangle: the base layer's tail, or a wedge test, or a
  // fresh draw (the method's retry). Also finishes the lane-parallel draws of
  // develop_lanes.h, whose rectangle test runs eight at a time.
  double GaussianBeyondRectangle(int layer, double u) {
    const Ziggurat& z = Ziggurat::Get();
    if (layer == 0) return Tail(z.r, u < 0.0);  // the base layer's tail
    const double x = u * z.x[layer];
    const double f0 = std::exp(-0.5 * (z.x[layer] * z.x[layer] - x * x));
    const double f1 = std::exp(-0.5 * (z.x[layer + 1] * z.x[layer + 1] - x * x));
    if (f1 + Uniform() * (f0 - f1) < 1.0) return x;
    return Gaussian();
  }

  // The layers: x[i] the right edge of layer i (x[0] = V / f(R), x[1] = R,
  // x[128] = 0), each of area V under f(x) = exp(-x^2 / 2); ratio[i] =
  // x[i + 1] / x[i], the part of layer i inside the next one's rectangle.
  struct Ziggurat {
    static constexpr int kLayers = 128;
    static constexpr double kR = 3.442619855899;       // start of the tail
    static constexpr double kV = 9.91256303526217e-3;  // area of each layer
    double r = kR;
    double x[kLayers + 1];
    double ratio[kLayers];
    float x_float[kLayers];  // x and ratio rounded to float, for the lane kernels
    float ratio_float[kLayers];
    Ziggurat() {
      double f = std::exp(-0.5 * kR * kR);
      x[0] = kV / f;
      x[1] = kR;
      x[kLayers] = 0.0;
      for (int i = 2; i < kLayers; ++i) {
        x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
        f = std::exp(-0.5 * x[i] * x[i]);
      }
      for (int i = 0; i < kLayers; ++i) {
        ratio[i] = x[i + 1] / x[i];
        x_float[i] = static_cast<float>(x[i]);
        ratio_float[i] = static_cast<float>(ratio[i]);
      }
    }
    static const Ziggurat& Get() {
      static const Ziggurat table;
      return table;
    }
  };

  // Poisson with mean `lambda`: exact (Knuth) below 30, normal approximation
  // (mean lambda, variance lambda, clamped at 0) above.
  double Poisson(double lambda) {
    if (!(lambda > 0.0)) return 0.0;
    if (lambda < 30.0) {
      const double limit = std::exp(-lambda);
      double p = Uniform();
      int k = 0;
      while (p > limit) {
        p *= Uniform();
        ++k;
      }
      return k;
    }
    const double v = lambda + std::sqrt(lambda) * Gaussian();
    return v < 0.0 ? 0.0 : v;
  }

 private:
  // |x| > r from the normal's tail (Marsaglia 1964), signed.
  double Tail(double r, bool negative) {
    double x, y;
    do {
      x = std::log(Uniform()) / r;
      y = std::log(Uniform());
    } while (-2.0 * y < x * x);
    return negative ? x - r : r - x;
  }

  static std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace geoloc
