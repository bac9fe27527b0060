#include "geoloc/renderer/develop.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "develop_lanes.h"
#include "geoloc/random/random.h"
#include "geoloc/scenes/camera_model.h"

namespace geoloc::renderer {

std::string DevelopOptions::Check() const {
  if (!(exposure > 0.0) || !std::isfinite(exposure)) return "exposure must be > 0";
  if (!(gamma > 0.0) || !std::isfinite(gamma)) return "gamma must be > 0";
  if (!(electrons_at_white >= 0.0) || !std::isfinite(electrons_at_white)) {
    return "electrons_at_white must be >= 0";
  }
  if (!(read_noise_e >= 0.0) || !std::isfinite(read_noise_e)) return "read_noise_e must be >= 0";
  if (threads < 0) return "threads must be >= 0";
  return "";
}

namespace {

// A pixel's own scalar streams, for the draws the lanes leave: keys (seed,
// frame, tag << 32 | y << 14 | x), x and y below 2^14 (kMaxImageSidePx). The
// tags ("PXZG", "PXPO", "PXRG") keep them apart from the rows' keys (< 2^14)
// and from the harness's streams ("NOIS" << 32 | k, sensor_simulator.h).
enum class PixelStream : std::uint64_t {
  kZiggurat = 0x50585A47ull,  // the ziggurat's finish of a grey pixel's normal
  kPoisson = 0x5058504Full,   // a dark grey pixel's exact Poisson
  kColour = 0x50585247ull,    // every draw of a colour (or grey scalar-path) pixel
};
Random PixelRandom(std::uint64_t seed, std::uint64_t frame, PixelStream stream, int x, int y) {
  return Random(seed, frame,
                static_cast<std::uint64_t>(stream) << 32 | static_cast<std::uint64_t>(y) << 14 |
                    static_cast<std::uint64_t>(x));
}

// A linear value (after noise) as an 8-bit level.
inline std::uint8_t Encode(float linear, bool linear_output, float inv_gamma) {
  const float clamped = std::clamp(linear, 0.0f, 1.0f);
  const float encoded = linear_output ? clamped : std::pow(clamped, inv_gamma);
  // Round half up, as std::lround does for these non-negative values: the
  // integer part plus one where the fraction (exact in float below 256) is
  // at least a half. No library call, and the loop over a row vectorises.
  const float level = encoded * 255.0f;
  const int whole = static_cast<int>(level);
  return static_cast<std::uint8_t>(whole + (level - static_cast<float>(whole) >= 0.5f ? 1 : 0));
}

// Restrict: the byte stores must not make the compiler reload the inputs.
void EncodeRow(const float* __restrict linear, int n, bool linear_output, float inv_gamma,
               std::uint8_t* __restrict out) {
  if (linear_output) {
    for (int x = 0; x < n; ++x) out[x] = Encode(linear[x], true, inv_gamma);
  } else {
    for (int x = 0; x < n; ++x) out[x] = Encode(linear[x], false, inv_gamma);
  }
}

}  // namespace

ImageU8 Develop(const Film& film, const DevelopOptions& o, std::uint64_t frame_index, int x0_px,
                int y0_px) {
  if (const std::string bad = o.Check(); !bad.empty()) {
    throw std::invalid_argument("DevelopOptions: " + bad);
  }
  if (x0_px < 0 || y0_px < 0 || x0_px + film.width() > scenes::kMaxImageSidePx ||
      y0_px + film.height() > scenes::kMaxImageSidePx) {
    throw std::invalid_argument("Develop: the film's window (" + std::to_string(x0_px) + ", " +
                                std::to_string(y0_px) + ") + " + std::to_string(film.width()) +
                                " x " + std::to_string(film.height()) + " lies beyond " +
                                std::to_string(scenes::kMaxImageSidePx) + " px");
  }
  ImageU8 image;
  image.width = film.width();
  image.height = film.height();
  image.channels = o.rgb ? 3 : 1;
  image.pixels.resize(static_cast<size_t>(image.width) * image.height * image.channels);
  const float exposure = static_cast<float>(o.exposure);
  const float inv_gamma = static_cast<float>(1.0 / o.gamma);
  const double full_well = o.electrons_at_white;
  const bool noisy = full_well > 0.0;
  const double read_variance = o.read_noise_e * o.read_noise_e;
  const bool linear_output = o.gamma == 1.0;  // no std::pow per pixel

  // Colour, and noise-free grey: pixel by pixel.
  const auto develop_rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      std::uint8_t* out = &image.pixels[static_cast<size_t>(y) * image.width * image.channels];
      for (int x = 0; x < image.width; ++x) {
        const Rgb m = film.Mean(x, y);
        // Constructed only when drawn from (a few hashes).
        std::optional<Random> rng;
        if (noisy)
          rng = PixelRandom(o.seed, frame_index, PixelStream::kColour, x0_px + x, y0_px + y);
        float values[3] = {m.r, m.g, m.b};
        if (!o.rgb) values[0] = film.grey() ? m.r : m.Luminance();
        for (int c = 0; c < image.channels; ++c) {
          float linear = std::max(0.0f, values[c] * exposure);
          if (noisy) {
            // Poisson(mean) + N(0, read noise); above a mean of 30, where the
            // Poisson is its normal approximation, the sum is one normal draw.
            const double mean = std::min(linear, 4.0f) * full_well;
            const double electrons =
                mean >= 30.0
                    ? std::max(0.0, mean + std::sqrt(mean + read_variance) * rng->Gaussian())
                    : rng->Poisson(mean) + o.read_noise_e * rng->Gaussian();
            linear = static_cast<float>(electrons / full_well);
          }
          *out++ = Encode(linear, linear_output, inv_gamma);
        }
      }
    }
  };

  // Noisy grey (what the detector sees), a row at a time: the same model,
  // the normals drawn eight pixels at a time from each pixel's hashed bits
  // (develop_lanes.h, keyed by the row's generator (seed, frame, image row)),
  // the draws the lanes leave and the dark pixels' exact Poisson finished by
  // the pixel's own generators (PixelRandom).
  const int padded =
      (image.width + develop_lanes::kLanes - 1) / develop_lanes::kLanes * develop_lanes::kLanes;
  const float full_well_f = static_cast<float>(full_well);
  const auto develop_grey_noisy_rows = [&](int y0, int y1) {
    // The padding lanes are "bright", so that they never flag a dark pixel.
    std::vector<float> mean(padded, develop_lanes::kNormalFromElectrons), normal(padded),
        linear(padded);
    std::vector<std::int8_t> layer(padded);
    const float gain = exposure;
    const float well = full_well_f;
    for (int y = y0; y < y1; ++y) {
      const int image_y = y0_px + y;
      const std::uint64_t row_key =
          Random(o.seed, frame_index, static_cast<std::uint64_t>(image_y)).Next();
      film.MeanGreyRow(y, mean.data());
      float* const m = mean.data();
      for (int x = 0; x < image.width; ++x)
        m[x] = std::min(std::max(0.0f, m[x] * gain), 4.0f) * well;
      develop_lanes::DrawNormals(row_key, x0_px, padded, normal.data(), layer.data(), o.simd);
      // About one draw in 36 is left (2.8 %); skip eight at a time where none is.
      for (int x0 = 0; x0 < image.width; x0 += develop_lanes::kLanes) {
        std::uint64_t word;
        std::memcpy(&word, &layer[x0], sizeof word);
        if (word == ~std::uint64_t{0}) continue;  // all eight -1
        for (int x = x0; x < std::min(x0 + develop_lanes::kLanes, image.width); ++x) {
          if (layer[x] >= 0) {
            Random rng =
                PixelRandom(o.seed, frame_index, PixelStream::kZiggurat, x0_px + x, image_y);
            normal[x] = static_cast<float>(rng.GaussianBeyondRectangle(layer[x], normal[x]));
          }
        }
      }
      float* const e = linear.data();
      const bool any_dark = develop_lanes::ShotAndReadNoise(
          m, normal.data(), padded, static_cast<float>(read_variance), e, o.simd);
      for (int x = 0; any_dark && x < image.width; ++x) {
        if (e[x] < 0.0f) {  // dark: exact Poisson shot noise, then the read noise
          Random rng = PixelRandom(o.seed, frame_index, PixelStream::kPoisson, x0_px + x, image_y);
          e[x] = static_cast<float>(rng.Poisson(m[x]) + o.read_noise_e * normal[x]);
        }
      }
      for (int x = 0; x < image.width; ++x) e[x] /= well;
      EncodeRow(e, image.width, linear_output, inv_gamma,
                &image.pixels[static_cast<size_t>(y) * image.width]);
    }
  };
  const int threads = o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, image.height, 16),
                      [&](const tbb::blocked_range<int>& r) {
                        if (noisy && image.channels == 1) {
                          develop_grey_noisy_rows(r.begin(), r.end());
                        } else {
                          develop_rows(r.begin(), r.end());
                        }
                      });
  });
  return image;
}

}  // namespace geoloc::renderer
