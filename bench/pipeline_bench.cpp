// Throughput of the rendered pipeline (issue 4): render -> AprilTag ->
// estimate at 1280 x 960, 1 spp, on all cores (2 here), no frames saved,
// with the per-stage split. Rendering of frame k+1 overlaps the detection of
// frame k (RenderedSourceOptions::prefetch). Run at AprilTag's own default
// quad_decimate (2: quads found on a half-size image, edges refined at full
// resolution) and at the bundled scenarios' 1; the detection-error counters
// (detected vs analytic centre) show what the decimation costs in accuracy.
//   ./build/release/bench/pipeline_bench
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "geoloc/harness/detection_stats.h"
#include "geoloc/harness/evaluation.h"
#include "geoloc/harness/rendered_source.h"
#include "geoloc/harness/source_config.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using namespace geoloc;

scenes::Scenario Scenario(int width, int height, int spp, int quad_decimate) {
  return scenes::LoadScenario(
      std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
      {"camera.width_px=" + std::to_string(width), "camera.height_px=" + std::to_string(height),
       "render.spp=" + std::to_string(spp),
       "detector.quad_decimate=" + std::to_string(quad_decimate)});
}

// Frames per second through render + detect over the whole flight, then the
// estimation of that flight; counters give the per-frame split.
void BM_RenderedPipeline(benchmark::State& state) {
  const scenes::Scenario s =
      Scenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
               static_cast<int>(state.range(2)), static_cast<int>(state.range(4)));
  // The scenario's detector block (quad_decimate included), as `geoloc run`.
  harness::RenderedSourceOptions options = harness::RenderedSourceOptionsFor(s, 0);
  options.prefetch = state.range(3) != 0;
  double render_ms = 0, detect_ms = 0, wait_ms = 0, estimate_ms = 0;
  long frames = 0;
  harness::DetectionStats detections;
  for (auto _ : state) {
    harness::RenderedObservationSource source(s, 1, 0, options);
    const harness::Observations obs =
        harness::CollectObservations(s, source, [&](const harness::FrameObservation&) {
          render_ms += source.last_stats().render_ms;
          detect_ms += source.last_stats().detect_ms;
          wait_ms += source.last_stats().wait_ms;
        });
    frames += obs.frames_flown;
    harness::Accumulate(detections, harness::SummarizeDetections(obs));
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(harness::EstimateAndScore(s, obs, 0));
    estimate_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["render_ms"] = render_ms / frames;
  state.counters["detect_ms"] = detect_ms / frames;
  state.counters["wait_ms"] = wait_ms / frames;
  state.counters["estimate_ms_per_frame"] = estimate_ms / frames;
  state.counters["det_rms_px"] = detections.error_px.rms;
  state.counters["det_max_px"] = detections.error_max_px;
  state.counters["detected"] = detections.goi_detected + detections.target_detected;
  state.counters["in_view"] = detections.goi_in_view + detections.target_in_view;
  state.SetLabel(std::string(options.prefetch ? "render overlaps detect" : "serial") +
                 ", quad_decimate " + std::to_string(state.range(4)));
}

BENCHMARK(BM_RenderedPipeline)
    ->Args({1280, 960, 1, 1, 2})
    ->Args({1280, 960, 1, 0, 2})
    ->Args({1280, 960, 1, 1, 1})
    ->Args({1280, 960, 1, 0, 1})
    ->ArgNames({"w", "h", "spp", "overlap", "decimate"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
