#include "geoloc/renderer/sensor.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "random.h"

namespace geoloc::renderer {

std::string SensorOptions::Check() const {
  if (!(exposure > 0.0) || !std::isfinite(exposure)) return "exposure must be > 0";
  if (!(gamma > 0.0) || !std::isfinite(gamma)) return "gamma must be > 0";
  if (!(electrons_at_white >= 0.0) || !std::isfinite(electrons_at_white)) {
    return "electrons_at_white must be >= 0";
  }
  if (!(read_noise_e >= 0.0) || !std::isfinite(read_noise_e)) return "read_noise_e must be >= 0";
  if (threads < 0) return "threads must be >= 0";
  return "";
}

ImageU8 Develop(const Film& film, const SensorOptions& o, std::uint64_t frame_index) {
  if (const std::string bad = o.Check(); !bad.empty()) {
    throw std::invalid_argument("SensorOptions: " + bad);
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

  const auto develop_rows = [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      Random rng(o.seed, frame_index, static_cast<std::uint64_t>(y));
      std::uint8_t* out = &image.pixels[static_cast<size_t>(y) * image.width * image.channels];
      for (int x = 0; x < image.width; ++x) {
        const Rgb m = film.Mean(x, y);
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
                    ? std::max(0.0, mean + std::sqrt(mean + read_variance) * rng.Gaussian())
                    : rng.Poisson(mean) + o.read_noise_e * rng.Gaussian();
            linear = static_cast<float>(electrons / full_well);
          }
          const float clamped = std::clamp(linear, 0.0f, 1.0f);
          const float encoded = linear_output ? clamped : std::pow(clamped, inv_gamma);
          // Round half up, as std::lround does for these non-negative values
          // (the sum is exact in double), without its library call.
          *out++ = static_cast<std::uint8_t>(static_cast<double>(encoded * 255.0f) + 0.5);
        }
      }
    }
  };
  const int threads = o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, image.height, 16),
                      [&](const tbb::blocked_range<int>& r) { develop_rows(r.begin(), r.end()); });
  });
  return image;
}

}  // namespace geoloc::renderer
