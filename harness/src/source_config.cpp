#include "geoloc/harness/source_config.h"

#include <algorithm>
#include <thread>

namespace geoloc::harness {

RenderedSourceOptions RenderedSourceOptionsFor(const scenes::Scenario& s, int render_threads) {
  RenderedSourceOptions o;
  o.render_threads = render_threads;
  o.max_hamming = s.detector.max_hamming;
  o.detector.quad_decimate = s.detector.quad_decimate;
  o.detector.quad_sigma = s.detector.quad_sigma;
  o.detector.refine_edges = s.detector.refine_edges;
  o.detector.decode_sharpening = s.detector.decode_sharpening;
  o.detector.max_bits_corrected = std::max(2, s.detector.max_hamming);
  o.detector.threads = s.detector.threads;
  // One detector per core the run may use (at most 4: beyond that the
  // renderer, one thread ahead, is the bound); the results do not depend on it.
  const int cores =
      render_threads > 0 ? render_threads : static_cast<int>(std::thread::hardware_concurrency());
  o.detectors = std::clamp(cores, 1, 4);
  return o;
}

}  // namespace geoloc::harness
