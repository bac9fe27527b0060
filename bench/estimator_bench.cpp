// Per-run cost of the estimators on the paper's scenarios (the joint
// estimator on ~400 loiter bearings: goal under 5 ms).
//   ./build/release/bench/estimator_bench
#include <benchmark/benchmark.h>

#include <string>

#include "geoloc/estimator/calibration.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using namespace geoloc;

scenes::Scenario Paper(const std::string& name) {
  return scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/" + name + ".yaml");
}

harness::Observations Observe(const scenes::Scenario& s) {
  harness::SyntheticObservationSource source(s, 1, 0);
  return harness::CollectObservations(s, source);
}

void BM_PaperCalibrationOverflight(benchmark::State& state) {
  const scenes::Scenario s = Paper("overflight");
  const harness::Observations obs = Observe(s);
  for (auto _ : state) {
    benchmark::DoNotOptimize(estimator::CalibrateOverflight(
        obs.goi_bearings, scenes::BodyFromCamera(s.camera), harness::NoiseModelFor(s),
        harness::OverflightOptionsFor(s)));
  }
  state.counters["bearings"] = static_cast<double>(obs.goi_bearings.size());
}

void BM_PaperCalibrationLoiter(benchmark::State& state) {
  const scenes::Scenario s = Paper("loiter");
  const harness::Observations obs = Observe(s);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        estimator::CalibrateLoiter(obs.goi_bearings, scenes::BodyFromCamera(s.camera),
                                   harness::NoiseModelFor(s), harness::LoiterOptionsFor(s)));
  }
  state.counters["bearings"] = static_cast<double>(obs.goi_bearings.size());
}

// The joint ML alone, from the paper's calibration, on the loiter's ~400 bearings.
void BM_JointEstimatorLoiter(benchmark::State& state) {
  const scenes::Scenario s = Paper("loiter");
  const harness::Observations obs = Observe(s);
  const auto R = scenes::BodyFromCamera(s.camera);
  const auto noise = harness::NoiseModelFor(s);
  const auto paper =
      estimator::CalibrateLoiter(obs.goi_bearings, R, noise, harness::LoiterOptionsFor(s));
  estimator::JointEstimatorOptions o;
  o.second_order_bias_correction = state.range(0) != 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        estimator::EstimateJoint(obs.goi_bearings, R, noise, paper.calibration, o));
  }
  state.counters["bearings"] = static_cast<double>(obs.goi_bearings.size());
  state.SetLabel(o.second_order_bias_correction ? "with bias correction" : "no bias correction");
}

// One whole synthetic Monte Carlo run: observe, every estimator, score.
void BM_SyntheticRun(benchmark::State& state) {
  const scenes::Scenario s = Paper(state.range(0) == 0 ? "overflight" : "loiter");
  std::uint64_t run = 0;
  for (auto _ : state) benchmark::DoNotOptimize(harness::RunSynthetic(s, 1, run++));
  state.SetLabel(s.name);
}

BENCHMARK(BM_PaperCalibrationOverflight)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCalibrationLoiter)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JointEstimatorLoiter)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SyntheticRun)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
