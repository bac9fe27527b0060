#pragma once
// A small, platform-independent generator (xoshiro256**, seeded by
// SplitMix64 from a tuple of keys) with the draws the sensor needs. Unlike
// the std distributions its sequence is fixed by this code alone.
#include <cmath>
#include <cstdint>

namespace geoloc::renderer {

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

  // Standard normal (Box-Muller: each pair of uniforms gives two values,
  // the second kept for the next call).
  double Gaussian() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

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
  static std::uint64_t Mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace geoloc::renderer
