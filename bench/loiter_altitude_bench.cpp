// Speed of the loiter altitude stage: EstimateLoiterAltitude,
// eqs (12)-(14), on the paper's loiter (Sec. IV: 45 m, 73 m radius, 3.44
// m/s, 4 Hz, side camera at 45 degrees; about 400 bearings and 20,000
// pairs over S_pt), against the 3 x 3 LU formulation it replaced
// (tests/estimator/loiter_altitude_reference.h), measured in the same run.
// The stage runs once per fixed-point step of eq (16) and once more at the
// end, so its cost per Monte Carlo run is the per-call time times the
// calls CalibrateLoiter makes on the same bearings (printed). Goal: at most
// 1 ms a run.
//   ./build/release/bench/loiter_altitude_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>

#include "geoloc/estimator/calibration.h"
#include "geoloc/estimator/relative_altitude.h"
#include "loiter_altitude_reference.h"
#include "synthetic_geometry.h"

namespace {

using namespace geoloc;

const double kBias = 30.0 * M_PI / 180;

struct Loiter {
  Eigen::Matrix3d Rbc;
  std::vector<estimator::Bearing> bearings;
};

// The paper's loiter with its navigation and pixel noise.
const Loiter& PaperLoiter() {
  static const Loiter loiter = [] {
    Loiter l;
    l.Rbc = geometry::RotationBodyFromCamera(geometry::CameraMount::kSide, M_PI / 4);
    l.bearings = test::ExactBearings(test::LoiterFrames(), l.Rbc, Eigen::Vector3d::Zero(), kBias);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    for (estimator::Bearing& b : l.bearings) {
      b.nav.p_in_nav += Eigen::Vector3d(0.6 * g(rng), 0.6 * g(rng), 1.5 * g(rng));
      b.xy_image += Eigen::Vector2d(g(rng), g(rng)) / 1910.0;
    }
    return l;
  }();
  return loiter;
}

template <typename Solve>
void Measure(benchmark::State& state, Solve solve) {
  const Loiter& l = PaperLoiter();
  int pairs = 0;
  for (auto _ : state) {
    const estimator::RelativeAltitudeResult r = solve(l.bearings, l.Rbc, kBias, {});
    pairs = r.pairs_used;
    benchmark::DoNotOptimize(r.h_m);
  }
  state.counters["bearings"] = static_cast<double>(l.bearings.size());
  state.counters["pairs"] = pairs;
}

void BM_LoiterAltitudeReferenceLu(benchmark::State& state) {
  Measure(state, test::ReferenceLoiterAltitudeLu);
}

void BM_LoiterAltitudeClosedForm(benchmark::State& state) {
  Measure(state, estimator::EstimateLoiterAltitude);
}

BENCHMARK(BM_LoiterAltitudeReferenceLu)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_LoiterAltitudeClosedForm)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
// Interleaved again, to see the drift of a shared machine.
BENCHMARK(BM_LoiterAltitudeReferenceLu)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_LoiterAltitudeClosedForm)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// Keeps each benchmark's CPU time per call, for the ratio printed at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      const double us = r.GetAdjustedCPUTime();  // microseconds (the unit above)
      auto& list = name.find("Reference") != std::string::npos ? reference : closed_form;
      list.push_back(us);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::vector<double> reference, closed_form;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const Loiter& l = PaperLoiter();
  estimator::LoiterCalibrationOptions options;
  const estimator::CalibrationResult c =
      estimator::CalibrateLoiter(l.bearings, l.Rbc, test::PaperNoise(), options);
  const int calls = c.iterations + 1;  // one per fixed-point step, one for the converged bias
  const std::size_t rounds = std::min(reporter.reference.size(), reporter.closed_form.size());
  for (std::size_t k = 0; k < rounds; ++k) {
    const double ref = reporter.reference[k], now = reporter.closed_form[k];
    std::printf(
        "round %zu: closed form %.1f us a call, LU reference %.1f us; ratio new / old %.4f; "
        "%d calls a run (CalibrateLoiter's steps + 1): %.3f ms a run (goal <= 1 ms), was %.3f ms\n",
        k + 1, now, ref, now / ref, calls, calls * now * 1e-3, calls * ref * 1e-3);
  }
  if (c.status != estimator::Status::kOk) {
    std::printf("CalibrateLoiter failed: %s\n", c.message.c_str());
    return 1;
  }
  return 0;
}
