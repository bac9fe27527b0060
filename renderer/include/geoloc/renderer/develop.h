#pragma once
// Image development (the camera's imaging chip, called "develop" here so
// that "sensor" means only the navigation sensors of scenes' `sensors:`): a
// film's linear radiance -> exposure -> Poisson-Gaussian
// noise -> gamma -> 8-bit pixels. A pixel's noise is a function of (seed,
// frame index, its image row and column) alone (develop.cpp), so an image
// does not depend on how many threads made it, and a window of the image
// (render.region: tags) develops to the same bytes as those pixels of the
// whole frame. Shot noise is Poisson: exact below a mean of 30 electrons,
// above it the normal approximation, drawn together with the read noise as
// one normal of variance mean + read_noise_e^2.
#include <cstdint>
#include <string>

#include "geoloc/renderer/film.h"
#include "geoloc/renderer/image_io.h"

namespace geoloc::renderer {

struct DevelopOptions {
  double exposure = 1.0;            // linear gain, radiance -> [0, 1] full scale, unitless
  double gamma = 1.0;               // encoded = linear^(1/gamma), unitless
  double electrons_at_white = 0.0;  // Poisson photo-electrons at full scale; 0 = no shot noise
  double read_noise_e = 0.0;        // Gaussian read noise, electrons rms
  std::uint64_t seed = 1;           // noise seed
  bool rgb = false;                 // 3 channels; else grey (Rec. 709 luminance)
  int threads = 0;                  // rows in parallel (0 = all cores); does not change the result
  bool simd = true;  // AVX2 kernels where the CPU has them (false: portable; same bits)

  // Empty when valid.
  std::string Check() const;
};

// `film` holds image pixels x0_px .. x0_px + width - 1 of rows y0_px ..
// y0_px + height - 1 (a window; 0, 0 for the whole image); they key the noise.
// Throws std::invalid_argument for bad options or a window beyond
// scenes::kMaxImageSidePx.
ImageU8 Develop(const Film& film, const DevelopOptions& options, std::uint64_t frame_index,
                int x0_px = 0, int y0_px = 0);

}  // namespace geoloc::renderer
