// The sensor stage against its model: the noise generator's normal draws,
// scalar and lane-parallel, against the standard normal (moments and tail
// probabilities), and the
// developed pixels of a flat film against the Poisson-Gaussian model's mean
// and variance, in the normal and the exact-Poisson regime.
#include "geoloc/renderer/develop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "develop_lanes.h"
#include "geoloc/random/random.h"  // the generator the sensor draws from
#include "geoloc/renderer/film.h"

namespace geoloc::renderer {
namespace {

// Moments and tail probabilities of n draws against the standard normal.
void ExpectStandardNormal(const std::vector<double>& draws) {
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  const double limits[] = {1.0, 2.0, 3.0, 3.442619855899, 4.0};  // 3.44: the ziggurat's tail start
  int beyond[5] = {};
  for (const double x : draws) {
    ASSERT_TRUE(std::isfinite(x));
    m1 += x;
    m2 += x * x;
    m3 += x * x * x;
    m4 += x * x * x * x;
    for (int k = 0; k < 5; ++k) beyond[k] += std::fabs(x) > limits[k];
  }
  const double n = static_cast<double>(draws.size());
  // Standard errors: mean 1/sqrt(n), variance sqrt(2/n), skewness sqrt(6/n),
  // kurtosis sqrt(24/n); bounds at 5 of them.
  EXPECT_NEAR(m1 / n, 0.0, 5 * std::sqrt(1 / n));
  EXPECT_NEAR(m2 / n, 1.0, 5 * std::sqrt(2 / n));
  EXPECT_NEAR(m3 / n, 0.0, 5 * std::sqrt(6 / n));
  EXPECT_NEAR(m4 / n, 3.0, 5 * std::sqrt(24 / n * 4));  // 4th moment: var 96/n
  for (int k = 0; k < 5; ++k) {
    const double p = std::erfc(limits[k] / std::sqrt(2.0));  // P(|x| > limit)
    const double sigma = std::sqrt(p * (1 - p) / n);
    EXPECT_NEAR(beyond[k] / n, p, 5 * sigma) << "|x| > " << limits[k];
  }
}

constexpr int kDraws = 4'000'000;

TEST(Random, GaussianHasTheStandardNormalsMomentsAndTails) {
  Random rng(1, 2, 3);
  std::vector<double> draws(kDraws);
  for (double& x : draws) x = rng.Gaussian();
  ExpectStandardNormal(draws);
}

// The sensor's lane-parallel draws (each pixel's hashed bits through the
// rectangle test, the rest finished by a scalar generator, as Develop does),
// with both kernels, over many rows of keys as Develop draws them.
TEST(Random, LaneNormalsHaveTheStandardNormalsMomentsAndTails) {
  for (const bool simd : {true, false}) {
    SCOPED_TRACE(simd ? "AVX2 where the CPU has it" : "portable");
    constexpr int kRow = 1024;
    std::vector<float> normal(kRow);
    std::vector<std::int8_t> layer(kRow);
    std::vector<double> draws;
    draws.reserve(kDraws);
    int finished_by_scalar = 0;
    Random finish(4, 5, 6);
    for (std::uint64_t row = 0; static_cast<int>(draws.size()) < kDraws; ++row) {
      const std::uint64_t key = Random(4, 5, row).Next();
      develop_lanes::DrawNormals(key, 0, kRow, normal.data(), layer.data(), simd);
      for (int x = 0; x < kRow; ++x) {
        if (layer[x] >= 0) {
          normal[x] = static_cast<float>(finish.GaussianBeyondRectangle(layer[x], normal[x]));
          ++finished_by_scalar;
        }
        draws.push_back(normal[x]);
      }
    }
    ExpectStandardNormal(draws);
    // Each of the 128 layers is drawn alike and leaves 1 - ratio of its
    // draws to the scalar finish.
    const Random::Ziggurat& z = Random::Ziggurat::Get();
    double left = 0.0;
    for (int i = 0; i < Random::Ziggurat::kLayers; ++i) left += (1.0 - z.ratio[i]) / 128.0;
    const double n = static_cast<double>(draws.size());
    EXPECT_NEAR(finished_by_scalar / n, left, 5 * std::sqrt(left * (1 - left) / n));
  }
}

// Per-pixel draws must not correlate with their neighbours: the correlation
// of each pixel's normal with the next column's, the next row's and the next
// diagonal's over 2^20 pixels, against 0 (standard error 1/sqrt(n)).
TEST(Random, LaneNormalsOfNeighbouringPixelsAreUncorrelated) {
  constexpr int kWidth = 1024, kHeight = 1024;
  std::vector<float> image(static_cast<size_t>(kWidth) * kHeight);
  std::vector<std::int8_t> layer(kWidth);
  Random finish(1, 2, 3);
  for (int y = 0; y < kHeight; ++y) {
    float* row = &image[static_cast<size_t>(y) * kWidth];
    develop_lanes::DrawNormals(Random(9, 9, static_cast<std::uint64_t>(y)).Next(), 0, kWidth, row,
                               layer.data(), true);
    for (int x = 0; x < kWidth; ++x) {
      if (layer[x] >= 0)
        row[x] = static_cast<float>(finish.GaussianBeyondRectangle(layer[x], row[x]));
    }
  }
  const auto correlation = [&](int dx, int dy) {
    double s = 0.0;
    long long n = 0;
    for (int y = 0; y + dy < kHeight; ++y) {
      for (int x = 0; x + dx < kWidth; ++x) {
        s += static_cast<double>(image[static_cast<size_t>(y) * kWidth + x]) *
             image[static_cast<size_t>(y + dy) * kWidth + x + dx];
        ++n;
      }
    }
    return std::pair{s / static_cast<double>(n), 5.0 / std::sqrt(static_cast<double>(n))};
  };
  for (const auto& [dx, dy] : {std::pair{1, 0}, {0, 1}, {1, 1}, {8, 0}, {16, 0}}) {
    const auto [rho, bound] = correlation(dx, dy);
    EXPECT_NEAR(rho, 0.0, bound) << "offset (" << dx << ", " << dy << ")";
  }
}

// A window of the image develops to the same bytes as those pixels of the
// whole frame (render.region: tags): grey with dark pixels (exact Poisson)
// and bright ones, both kernels, and colour.
TEST(Sensor, AWindowDevelopsToTheSamePixelsAsTheWholeFrame) {
  const int w = 203, h = 57, x0 = 37, y0 = 11, ww = 61, wh = 23;
  for (const bool rgb : {false, true}) {
    Film whole(w, h, 1, !rgb), window(ww, wh, 1, !rgb);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const Rgb value(0.004f * static_cast<float>(x + y), 0.003f * static_cast<float>(x),
                        0.002f * static_cast<float>(y));
        whole.Add(x, y, value);
        if (x >= x0 && x < x0 + ww && y >= y0 && y < y0 + wh) window.Add(x - x0, y - y0, value);
      }
    }
    for (const bool simd : {true, false}) {
      DevelopOptions o;
      o.electrons_at_white = 3000.0;
      o.read_noise_e = 4.0;
      o.rgb = rgb;
      o.simd = simd;
      const ImageU8 full = Develop(whole, o, 5);
      const ImageU8 part = Develop(window, o, 5, x0, y0);
      const int c = full.channels;
      ASSERT_EQ(part.channels, c);
      int differ = 0;
      for (int y = 0; y < wh; ++y) {
        for (int x = 0; x < ww * c; ++x) {
          differ += part.pixels[static_cast<size_t>(y) * ww * c + x] !=
                    full.pixels[static_cast<size_t>(y + y0) * w * c + x0 * c + x];
        }
      }
      EXPECT_EQ(differ, 0) << (rgb ? "rgb" : "grey") << (simd ? ", simd" : ", portable");
      // And the noise is there: another origin gives other bytes.
      EXPECT_NE(Develop(window, o, 5, x0 + 1, y0).pixels, part.pixels);
    }
  }
}

// The AVX2 and the portable kernels give the same image, bit for bit: a row
// width that is not a multiple of the lanes, dark pixels (exact Poisson),
// bright ones and clipped ones, with and without gamma.
TEST(Sensor, SimdAndPortableKernelsGiveTheSameImage) {
  const int w = 203, h = 37;
  Film film(w, h, 4, true);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int k = 0; k < 4; ++k) film.Add(x, y, Rgb(0.006f * static_cast<float>(x + y + k)));
    }
  }
  for (const double gamma : {1.0, 2.2}) {
    DevelopOptions o;
    o.electrons_at_white = 5000.0;
    o.read_noise_e = 4.0;
    o.gamma = gamma;
    const ImageU8 simd = Develop(film, o, 7);
    o.simd = false;
    const ImageU8 portable = Develop(film, o, 7);
    ASSERT_EQ(simd.pixels.size(), static_cast<size_t>(w * h));
    EXPECT_EQ(simd.pixels, portable.pixels) << "gamma " << gamma;
  }
}

TEST(Random, SameKeysSameSequence) {
  Random a(7, 8, 9), b(7, 8, 9), c(7, 8, 10);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.Gaussian();
    EXPECT_EQ(x, b.Gaussian());
    differ += x != c.Gaussian();
  }
  EXPECT_GT(differ, 990);
}

struct Moments {
  double mean = 0.0;      // 8-bit values
  double variance = 0.0;  // 8-bit values squared
};

Moments DevelopFlat(float radiance, const DevelopOptions& options) {
  const int w = 1000, h = 1000;
  Film film(w, h, 1, /*grey=*/true);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) film.Add(x, y, Rgb(radiance));
  }
  const ImageU8 image = Develop(film, options, 5);
  double s = 0, s2 = 0;
  for (std::uint8_t v : image.pixels) {
    s += v;
    s2 += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(image.pixels.size());
  return {s / n, s2 / n - (s / n) * (s / n)};
}

// The model's 8-bit moments by numerical integration: electrons E =
// Poisson(L full_well) + N(0, read^2) (one normal of the same mean and
// variance above 30 electrons, clamped at 0), then DN = round(255 clamp(E /
// full_well, 0, 1)).
Moments ModelMoments(double level, double full_well, double read_e) {
  const double mean_e = level * full_well;
  double s = 0.0, s2 = 0.0, total = 0.0;
  const auto add = [&](double electrons, double weight) {
    const double linear = std::min(std::max(electrons, 0.0) / full_well, 1.0);
    const double dn = std::floor(255.0 * linear + 0.5);
    s += weight * dn;
    s2 += weight * dn * dn;
    total += weight;
  };
  const auto normal = [&](double centre, double sigma, double weight) {
    constexpr int kSteps = 4000;  // over +-8 sigma
    for (int i = 0; i <= kSteps; ++i) {
      const double z = -8.0 + 16.0 * i / kSteps;
      add(centre + sigma * z, weight * std::exp(-0.5 * z * z));
    }
  };
  if (mean_e >= 30.0) {
    normal(mean_e, std::sqrt(mean_e + read_e * read_e), 1.0);
  } else {
    for (int k = 0; k < 200; ++k) {
      const double p = std::exp(k * std::log(mean_e) - mean_e - std::lgamma(k + 1.0));
      if (p > 1e-16) normal(k, read_e, p);
    }
  }
  return {s / total, s2 / total - (s / total) * (s / total)};
}

TEST(Sensor, FlatFieldFollowsThePoissonGaussianModel) {
  DevelopOptions o;
  o.electrons_at_white = 2000.0;
  o.read_noise_e = 5.0;
  o.threads = 2;
  struct Case {
    float level;  // linear, full scale 1
    const char* regime;
  };
  for (const Case c : {Case{0.5f, "normal approximation"}, Case{0.25f, "normal approximation"},
                       Case{0.006f, "exact Poisson (12 electrons)"}}) {
    const Moments model = ModelMoments(c.level, o.electrons_at_white, o.read_noise_e);
    const Moments m = DevelopFlat(c.level, o);
    // 10^6 pixels: the mean's standard error is sigma / 1000, the variance's
    // about sigma^2 sqrt(2) / 1000.
    EXPECT_NEAR(m.mean, model.mean, 5 * std::sqrt(model.variance) / 1000) << c.regime;
    EXPECT_NEAR(m.variance / model.variance, 1.0, 5 * std::sqrt(2.0) / 1000 + 2e-3)
        << c.regime << ": variance " << m.variance << ", model " << model.variance;
  }
}

TEST(Sensor, NoiseDoesNotDependOnTheThreadCount) {
  Film film(64, 48, 1, true);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) film.Add(x, y, Rgb(0.01f * static_cast<float>(x)));
  }
  DevelopOptions o;
  o.electrons_at_white = 1000.0;
  o.read_noise_e = 3.0;
  o.threads = 1;
  const ImageU8 one = Develop(film, o, 3);
  o.threads = 2;
  EXPECT_EQ(Develop(film, o, 3).pixels, one.pixels);
  EXPECT_NE(Develop(film, o, 4).pixels, one.pixels);  // another frame, other noise
}

}  // namespace
}  // namespace geoloc::renderer
