// Throughput of the rendered pipeline (issues 4 and 14): render -> AprilTag
// -> estimate at 1280 x 960, 1 spp, on all cores (2 here), no frames saved,
// with the per-stage split. Modes: serial (render, then detect); overlapped
// (one detector, frame k + 1 rendered while frame k is detected:
// RenderedSourceOptions::prefetch); N detectors (harness/frame_pipeline.h:
// one thread renders ahead, N detector instances on separate frames,
// results in frame order). Render alone (the same frames through the
// renderer and nothing else) is the baseline every mode is divided by, in
// the same run; after the table the ratios are printed, with the CPU time
// of a frame (user + system of the whole process) and the load average, so
// that a run on a shared machine can still be read. Run at AprilTag's own
// default quad_decimate (2: quads found on a half-size image, edges refined
// at full resolution) and at the bundled scenarios' 1; the detection-error
// counters (detected vs analytic centre) show what the decimation costs.
//   ./build/release/bench/pipeline_bench
//   ./build/release/bench/pipeline_bench --benchmark_filter='decimate:2'
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/renderer/frame_renderer.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using namespace geoloc;

scenes::Scenario Scenario(int width, int height, int spp, int quad_decimate) {
  return scenes::LoadScenario(
      std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
      {"camera.width_px=" + std::to_string(width), "camera.height_px=" + std::to_string(height),
       "render.spp=" + std::to_string(spp), "render.region=full",
       "detector.quad_decimate=" + std::to_string(quad_decimate)});
}

double CpuMs() {  // user + system time of the process so far
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 +
         (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

// The baseline: every frame of the flight rendered (with the sensor model)
// on all cores, nothing detected.
void BM_RenderAlone(benchmark::State& state) {
  const scenes::Scenario s =
      Scenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
               static_cast<int>(state.range(2)), 2);
  const auto renderer = renderer::MakeFrameRenderer(s, 0);
  long frames = 0;
  double cpu_ms = 0;
  for (auto _ : state) {
    const double c0 = CpuMs();
    for (int k = 0; k < scenes::FrameCount(s); ++k) {
      benchmark::DoNotOptimize(renderer->Render(k));
      ++frames;
    }
    cpu_ms += CpuMs() - c0;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = cpu_ms / frames;
}

BENCHMARK(BM_RenderAlone)
    ->Args({1280, 960, 1})
    ->ArgNames({"w", "h", "spp"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Frames per second through render + detect over the whole flight, then the
// estimation of that flight; counters give the per-frame split. Mode 0:
// serial; 1: overlapped (one detector); N >= 2: N detectors.
void BM_RenderedPipeline(benchmark::State& state) {
  const scenes::Scenario s =
      Scenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
               static_cast<int>(state.range(2)), static_cast<int>(state.range(4)));
  const int mode = static_cast<int>(state.range(3));
  // The scenario's detector block (quad_decimate included), as `geoloc run`.
  harness::RenderedSourceOptions options = harness::RenderedSourceOptionsFor(s, 0);
  options.prefetch = mode != 0;
  options.detectors = mode >= 2 ? mode : 1;
  double render_ms = 0, detect_ms = 0, wait_ms = 0, estimate_ms = 0, cpu_ms = 0;
  long frames = 0;
  harness::DetectionStats detections;
  for (auto _ : state) {
    const double c0 = CpuMs();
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
    cpu_ms += CpuMs() - c0;
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = cpu_ms / frames;
  state.counters["render_ms"] = render_ms / frames;
  state.counters["detect_ms"] = detect_ms / frames;
  state.counters["wait_ms"] = wait_ms / frames;
  state.counters["estimate_ms_per_frame"] = estimate_ms / frames;
  state.counters["det_rms_px"] = detections.error_px.rms;
  state.counters["det_max_px"] = detections.error_max_px;
  state.counters["detected"] = detections.goi_detected + detections.target_detected;
  state.counters["in_view"] = detections.goi_in_view + detections.target_in_view;
  state.SetLabel((mode == 0   ? std::string("serial")
                  : mode == 1 ? std::string("overlapped")
                              : std::to_string(mode) + " detectors") +
                 ", quad_decimate " + std::to_string(state.range(4)));
}

BENCHMARK(BM_RenderedPipeline)
    ->Args({1280, 960, 1, 0, 2})
    ->Args({1280, 960, 1, 1, 2})
    ->Args({1280, 960, 1, 2, 2})
    ->Args({1280, 960, 1, 3, 2})
    ->Args({1280, 960, 1, 0, 1})
    ->Args({1280, 960, 1, 1, 1})
    ->Args({1280, 960, 1, 2, 1})
    ->ArgNames({"w", "h", "spp", "mode", "decimate"})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// After the table: each pipeline's frames/s against render alone, and the
// multi-detector modes against serial and overlapped, all of this run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const auto fps = run.counters.find("frames_per_s");
      const auto cpu = run.counters.find("cpu_ms_per_frame");
      if (fps != run.counters.end()) fps_[run.benchmark_name()] = fps->second;
      if (cpu != run.counters.end()) cpu_[run.benchmark_name()] = cpu->second;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const std::string alone = "BM_RenderAlone/w:1280/h:960/spp:1/iterations:1/real_time";
    const auto name = [](int mode, int decimate) {
      return "BM_RenderedPipeline/w:1280/h:960/spp:1/mode:" + std::to_string(mode) +
             "/decimate:" + std::to_string(decimate) + "/iterations:1/real_time";
    };
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    std::printf("load average at the end: %.2f %.2f %.2f\n", load[0], load[1], load[2]);
    if (fps_.count(alone)) {
      std::printf("render alone: %.1f frames/s, %.1f ms CPU a frame\n",
                  static_cast<double>(fps_[alone]), static_cast<double>(cpu_[alone]));
    }
    for (const int decimate : {2, 1}) {
      for (int mode = 0; mode <= 3; ++mode) {
        const std::string n = name(mode, decimate);
        if (!fps_.count(n)) continue;
        const double fps = fps_[n];
        std::printf("quad_decimate %d, %-12s %5.1f frames/s, %5.1f ms CPU a frame", decimate,
                    (mode == 0   ? std::string("serial:")
                     : mode == 1 ? std::string("overlapped:")
                                 : std::to_string(mode) + " detectors:")
                        .c_str(),
                    fps, static_cast<double>(cpu_[n]));
        if (fps_.count(alone)) std::printf(", / render alone %.2f", fps / fps_[alone]);
        if (mode >= 2 && fps_.count(name(0, decimate))) {
          std::printf(", / serial %.2f", fps / fps_[name(0, decimate)]);
        }
        if (mode >= 2 && fps_.count(name(1, decimate))) {
          std::printf(", / overlapped %.2f", fps / fps_[name(1, decimate)]);
        }
        std::printf("\n");
      }
    }
  }

 private:
  std::map<std::string, double> fps_, cpu_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
