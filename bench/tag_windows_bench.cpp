// Rendered Monte Carlo in tag windows against full frames
// (docs/renderer.md "Tag windows"), in one run on the shared machine:
//
// * BM_Speed/S: the rendered Monte Carlo of the bundled tag scenario S
//   (0 overflight, 1 loiter), `kSpeedRuns` runs, render.region full and tags
//   alternated `kRounds` times (full, tags, full, tags, ...) so that both see
//   the same load; prints each time, the min and max of each, and the ratio
//   full / tags of the medians. The goal is a ratio of at least 10.
// * BM_Tables/0: Tables IV/V (the target error rms per method, h and delta
//   psi for the calibrating ones) of a 20-run rendered Monte Carlo of the
//   overflight, noise on, full against tags; prints each figure both ways
//   and the largest relative difference (the goal: within 2%), and the run
//   times.
//
//   ./build/release/bench/tag_windows_bench                        # both
//   ./build/release/bench/tag_windows_bench --benchmark_filter=Speed
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using namespace geoloc;

constexpr int kSpeedRuns = 2;
constexpr int kRounds = 3;
constexpr int kTableRuns = 20;

std::string Tags(int which) {
  return std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/" + (which == 0 ? "overflight" : "loiter") +
         "_tags.yaml";
}

harness::MonteCarloResult Run(int which, const char* region, int runs, double* seconds) {
  const scenes::Scenario s =
      scenes::LoadScenario(Tags(which), {std::string("render.region=") + region});
  harness::MonteCarloOptions o;
  o.runs = runs;
  o.mode = harness::SourceMode::kRendered;
  const auto t0 = std::chrono::steady_clock::now();
  harness::MonteCarloResult r = harness::RunMonteCarlo(s, o);
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void BM_Speed(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  std::vector<double> full, tags;
  for (auto _ : state) {
    for (int round = 0; round < kRounds; ++round) {
      double s = 0.0;
      benchmark::DoNotOptimize(Run(which, "full", kSpeedRuns, &s));
      full.push_back(s);
      benchmark::DoNotOptimize(Run(which, "tags", kSpeedRuns, &s));
      tags.push_back(s);
      std::printf("  %s round %d: full %.2f s, tags %.2f s, ratio %.1f\n",
                  which == 0 ? "overflight" : "loiter", round, full.back(), tags.back(),
                  full.back() / tags.back());
    }
  }
  const double ratio = Median(full) / Median(tags);
  state.counters["full_s_per_run"] = Median(full) / kSpeedRuns;
  state.counters["tags_s_per_run"] = Median(tags) / kSpeedRuns;
  state.counters["ratio"] = ratio;
  std::printf(
      "%s, %d runs, %d rounds: full %.2f s (%.2f..%.2f), tags %.3f s (%.3f..%.3f); ratio of the "
      "medians %.1f (per round %.1f..%.1f); goal >= 10\n",
      which == 0 ? "overflight" : "loiter", kSpeedRuns, kRounds, Median(full),
      *std::min_element(full.begin(), full.end()), *std::max_element(full.begin(), full.end()),
      Median(tags), *std::min_element(tags.begin(), tags.end()),
      *std::max_element(tags.begin(), tags.end()), ratio,
      *std::min_element(full.begin(), full.end()) / *std::max_element(tags.begin(), tags.end()),
      *std::max_element(full.begin(), full.end()) / *std::min_element(tags.begin(), tags.end()));
  state.SetLabel(std::string(which == 0 ? "overflight" : "loiter") + ", rendered Monte Carlo");
}

void BM_Tables(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  double worst = 0.0;
  for (auto _ : state) {
    double full_s = 0.0, tags_s = 0.0;
    const harness::MonteCarloResult full = Run(which, "full", kTableRuns, &full_s);
    const harness::MonteCarloResult tags = Run(which, "tags", kTableRuns, &tags_s);
    std::printf("%d runs: full %.1f s, tags %.1f s\n", kTableRuns, full_s, tags_s);
    std::printf("  %-12s %-14s %10s %10s %8s\n", "method", "rms", "full", "tags", "rel");
    for (const harness::MethodStats& f : full.methods) {
      const harness::MethodStats* t = tags.Find(f.name);
      if (!t) {
        std::printf("  %s: missing from the tags run\n", f.name.c_str());
        worst = INFINITY;
        continue;
      }
      std::vector<std::pair<const char*, std::pair<double, double>>> rows = {
          {"north_m", {f.north_m.rms, t->north_m.rms}},
          {"east_m", {f.east_m.rms, t->east_m.rms}},
          {"up_m", {f.up_m.rms, t->up_m.rms}}};
      if (f.calibrates) {
        rows.push_back({"h_m", {f.h_m.rms, t->h_m.rms}});
        rows.push_back({"yaw_bias_deg", {f.yaw_bias_deg.rms, t->yaw_bias_deg.rms}});
      }
      for (const auto& [name, v] : rows) {
        const double rel = v.first > 0 ? std::fabs(v.second - v.first) / v.first : 0.0;
        worst = std::max(worst, rel);
        std::printf("  %-12s %-14s %10.4f %10.4f %8.5f\n", f.name.c_str(), name, v.first, v.second,
                    rel);
      }
    }
    state.counters["full_s"] = full_s;
    state.counters["tags_s"] = tags_s;
  }
  state.counters["max_rel_diff"] = worst;
  std::printf("largest relative difference of an rms, tags against full: %.5f (goal <= 0.02)\n",
              worst);
  state.SetLabel("overflight, 20 runs, Tables IV/V rms");
}

BENCHMARK(BM_Speed)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Tables)->Arg(0)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
