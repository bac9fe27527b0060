#include "geoloc/harness/source_config.h"

#include <algorithm>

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
  return o;
}

}  // namespace geoloc::harness
