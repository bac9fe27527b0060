#include "geoloc/harness/imaging/source_config.h"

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
  // Full frames: a detector per core the run may use beside the renderer's
  // thread (at most 4: beyond that the renderer, one frame ahead, is the
  // bound). On 2 cores that is one, overlapped with the next frame's render,
  // which the pipeline bench measured as fast as two detectors on a quiet
  // machine (frames are CPU-bound at about 61 ms a frame, docs/performance.md).
  // Tag windows: one, overlapped; a window frame is a few ms of work, and the
  // pipeline's hand-offs made a rendered Monte Carlo 1.5x slower. The
  // results do not depend on it (tests/harness/imaging/frame_pipeline_test.cpp).
  const int cores =
      render_threads > 0 ? render_threads : static_cast<int>(std::thread::hardware_concurrency());
  o.detectors = s.render.region == scenes::RenderRegion::kTags ? 1 : std::clamp(cores - 1, 1, 4);
  return o;
}

std::unique_ptr<RenderedObservationSource> MakeRenderedSource(const scenes::Scenario& scenario,
                                                              std::uint64_t seed,
                                                              std::uint64_t run_index,
                                                              int render_threads) {
  return std::make_unique<RenderedObservationSource>(
      scenario, seed, run_index, RenderedSourceOptionsFor(scenario, render_threads));
}

}  // namespace geoloc::harness
