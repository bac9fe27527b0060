// Renderer speed and detector agreement (the figures: docs/performance.md).
//   build-render/bench/render_bench                      all of it
//   build-render/bench/render_bench --benchmark_filter=Render|Bare|SameWork
// At 1280x960 (the bundled scenario, scenes/tags/overflight_tags.yaml, made
// larger): Mrays/s and ms per frame for 1 and 4 spp on 1 and 2 threads, the
// bare Embree loop over the same primary rays (rtcIntersect1 and
// rtcIntersect16), and the ratio of the two. TagGrid runs the acceptance grid
// of viewing geometries and reports the detector's error against the
// sidecar's analytic pixels.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "geoloc/harness/imaging/tag_grid_check.h"
#include "geoloc/renderer/embree_frame_renderer.h"
#include "geoloc/renderer/tag_view.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using geoloc::renderer::EmbreeFrameRenderer;

constexpr int kFrame = 100;      // the UAV 14 m before the GOI; the tags ahead
constexpr int kCrateFrame = 70;  // the crate and its shadow in view (shadow rays traced)

const geoloc::scenes::Scenario& Scenario(int spp) {
  static std::map<int, geoloc::scenes::Scenario> cache;
  auto it = cache.find(spp);
  if (it == cache.end()) {
    it = cache
             .emplace(spp, geoloc::scenes::LoadScenario(
                               std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
                               {"camera.width_px=1280", "camera.height_px=960",
                                "render.spp=" + std::to_string(spp)}))
             .first;
  }
  return it->second;
}

// One renderer per (spp, threads), built outside the timing.
const EmbreeFrameRenderer& RendererFor(int spp, int threads) {
  static std::map<std::pair<int, int>, std::unique_ptr<EmbreeFrameRenderer>> cache;
  auto& r = cache[{spp, threads}];
  if (!r) r = std::make_unique<EmbreeFrameRenderer>(Scenario(spp), threads);
  return *r;
}

void BM_Render(benchmark::State& state) {
  const int spp = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const EmbreeFrameRenderer& r = RendererFor(spp, threads);
  const auto poses = r.setup().SamplePoses(state.range(2) != 0 ? kCrateFrame : kFrame);
  double ms = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    geoloc::renderer::Film film = r.tracer().Render(poses);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(film);
  }
  const double rays = 1280.0 * 960.0 * spp;
  state.counters["Mrays/s"] =
      benchmark::Counter(rays * 1e-6 * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["ms/frame"] = ms / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Render)
    ->ArgsProduct({{1, 4}, {1, 2}, {0}})
    ->Args({1, 2, 1})
    ->ArgNames({"spp", "threads", "crate"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Frame including the sensor model (noise, 8-bit), as `geoloc render` times it.
void BM_RenderAndDevelop(benchmark::State& state) {
  const int spp = static_cast<int>(state.range(0));
  const EmbreeFrameRenderer& r = RendererFor(spp, 2);
  double ms = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto frame = r.Render(kFrame);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(frame);
  }
  state.counters["ms/frame"] = ms / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RenderAndDevelop)
    ->Arg(4)
    ->ArgName("spp")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The sensor stage alone (shot and read noise, 8-bit), 1280 x 960.
void BM_Develop(benchmark::State& state) {
  const EmbreeFrameRenderer& r = RendererFor(1, 2);
  const geoloc::renderer::Film film = r.tracer().Render(r.setup().SamplePoses(kFrame));
  geoloc::renderer::DevelopOptions options =
      geoloc::renderer::DevelopOptionsFor(r.scenario().render);
  options.threads = static_cast<int>(state.range(0));
  std::uint64_t frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(geoloc::renderer::Develop(film, options, ++frame));
}
BENCHMARK(BM_Develop)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_BareEmbree(benchmark::State& state) {
  const bool packets = state.range(0) == 16;
  const int threads = static_cast<int>(state.range(1));
  const EmbreeFrameRenderer& r = RendererFor(1, threads);
  const auto pose = r.setup().SamplePoses(kFrame)[0];
  for (auto _ : state) benchmark::DoNotOptimize(r.tracer().TraceOnly(pose, packets));
  state.counters["Mrays/s"] =
      benchmark::Counter(1280.0 * 960.0 * 1e-6 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareEmbree)
    ->ArgsProduct({{1, 16}, {1, 2}})
    ->ArgNames({"packet", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same-work loop: the renderer's rays through rtcIntersect16,
// one bilinear texture tap per hit, the film (EmbreeTracer::TraceAndTap).
// The renderer's rate over this loop's, same spp and threads, is printed
// after the table.
void BM_SameWorkLoop(benchmark::State& state) {
  const int spp = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const EmbreeFrameRenderer& r = RendererFor(spp, threads);
  const auto poses = r.setup().SamplePoses(kFrame);
  double ms = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    geoloc::renderer::Film film = r.tracer().TraceAndTap(poses);
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(film);
  }
  state.counters["Mrays/s"] = benchmark::Counter(1280.0 * 960.0 * spp * 1e-6 * state.iterations(),
                                                 benchmark::Counter::kIsRate);
  state.counters["ms/frame"] = ms / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SameWorkLoop)
    ->ArgsProduct({{1, 4}, {1, 2}})
    ->ArgNames({"spp", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Camera set-up (the ray table) at 640 x 480 with the bundled lens
// (distortion on): the TabulatedCamera (pixel centres undistorted in
// parallel chunks, sub-samples interpolated), and for comparison the former
// way, one NormalizedFromPixels call over every sample position.
void BM_CameraSetup(benchmark::State& state) {
  const int spp = static_cast<int>(state.range(0));
  const bool direct = state.range(1) != 0;
  auto s = geoloc::scenes::LoadScenario(
      std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml",
      {"render.spp=" + std::to_string(spp)});
  const geoloc::scenes::CameraModel model(s.camera.intrinsics);
  const int w = model.intrinsics().width_px, h = model.intrinsics().height_px;
  for (auto _ : state) {
    if (!direct) {
      const geoloc::renderer::TabulatedCamera camera(model, spp);
      benchmark::DoNotOptimize(camera.Ray(w / 2, h / 2, 0));
      continue;
    }
    const int n = static_cast<int>(std::lround(std::sqrt(spp)));
    std::vector<Eigen::Vector2d> pixels;
    pixels.reserve(static_cast<size_t>(w) * h * spp);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        for (int k = 0; k < spp; ++k) {
          pixels.emplace_back(x + ((k % n) + 0.5) / n - 0.5, y + ((k / n) + 0.5) / n - 0.5);
        }
      }
    }
    benchmark::DoNotOptimize(model.NormalizedFromPixels(pixels));
  }
}
BENCHMARK(BM_CameraSetup)
    ->ArgsProduct({{1, 4}, {0, 1}})
    ->ArgNames({"spp", "direct"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The acceptance grid (harness/tag_grid_check.h; also `geoloc check`).
void BM_TagGrid(benchmark::State& state) {
  geoloc::harness::TagGridSummary s;
  for (auto _ : state) {
    geoloc::harness::AprilTagDetector detector;
    std::vector<geoloc::harness::TagCheckResult> results;
    for (const auto& c : geoloc::harness::TagAcceptanceGrid(std::string(GEOLOC_SOURCE_DIR) +
                                                            "/assets/ground_clutter.png")) {
      results.push_back(geoloc::harness::CheckTagView(c, {}, detector));
    }
    s = geoloc::harness::SummariseTagGrid(results, false);
  }
  state.counters["cases"] = s.cases;
  state.counters["detected"] = s.embree_detected;
  state.counters["centre_rms_px"] = s.centre_rms_px;
  state.counters["centre_max_px"] = s.centre_max_px;
  state.counters["corner_rms_px"] = s.corner_rms_px;
  state.counters["corner_max_px"] = s.corner_max_px;
}
BENCHMARK(BM_TagGrid)->Iterations(1)->Unit(benchmark::kMillisecond);

// Prints the ratio renderer / bare loop (1 spp, 2 threads) after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const auto it = run.counters.find("Mrays/s");
      if (it != run.counters.end()) rates_[run.benchmark_name()] = it->second;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto get = [&](const std::string& name) {
      const auto it = rates_.find(name);
      return it == rates_.end() ? 0.0 : static_cast<double>(it->second);
    };
    const double render = get("BM_Render/spp:1/threads:2/crate:0/real_time");
    for (const char* bare : {"BM_BareEmbree/packet:1/threads:2/real_time",
                             "BM_BareEmbree/packet:16/threads:2/real_time"}) {
      if (render > 0 && get(bare) > 0) {
        std::printf("renderer / bare loop (1 spp, 2 threads, %s): %.2f\n", bare,
                    render / get(bare));
      }
    }
    // The goal: the renderer's rays per second over
    // the same-work loop's (goal >= 0.9), same spp and threads, this run.
    for (const int spp : {1, 4}) {
      for (const int threads : {1, 2}) {
        const std::string suffix =
            "spp:" + std::to_string(spp) + "/threads:" + std::to_string(threads);
        const double renderer = get("BM_Render/" + suffix + "/crate:0/real_time");
        const double loop = get("BM_SameWorkLoop/" + suffix + "/real_time");
        if (renderer > 0 && loop > 0) {
          std::printf("renderer / same-work loop (%d spp, %d threads): %.2f\n", spp, threads,
                      renderer / loop);
        }
      }
    }
  }

 private:
  std::map<std::string, double> rates_;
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
