// Speed of `geoloc sweep`: an 11-point synthetic sweep (sigma_px
// 0 to 5 px by 0.5) of 200 runs of each paper scenario, methods paper and
// joint, on all cores, with the journal directory the command keeps. The goal
// is both sweeps in under 15 s on the 2-core development machine.
//
// The baseline, measured in the same run: the same 11 Monte Carlos called
// one after another with no study machinery and no journal; the sweep's
// ratio to it is what the machinery costs. Where the time goes: ms per run
// (one thread) of the loiter by method set (usual alone is the simulation
// and the observations; paper adds the Sec. III calibration, joint the
// Ceres joint calibration), and the camera model's projections and
// undistortions one point a call (the baseline) against batched (as used).
//   ./build/release/bench/sweep_bench
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/trajectory.h"

namespace {

using namespace geoloc;

constexpr int kRuns = 200;

std::string Paper(const std::string& name) {
  return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/" + name + ".yaml";
}

const char* Name(int which) { return which == 0 ? "overflight" : "loiter"; }

const std::vector<std::string> kSets = {"estimator.methods=[paper,joint]"};

std::map<std::string, double>& Seconds() {
  static std::map<std::string, double> s;
  return s;
}

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The 11 Monte Carlos alone: no study, no journal.
void BM_Baseline(benchmark::State& state) {
  const std::string name = Name(static_cast<int>(state.range(0)));
  const harness::SweepAxis axis = harness::ParseVary("sensors.sigma_px=0:5:0.5");
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const std::string& v : axis.values) {
      std::vector<std::string> sets = kSets;
      sets.push_back("sensors.sigma_px=" + v);
      const scenes::Scenario s = scenes::LoadScenario(Paper(name), sets);
      harness::MonteCarloOptions o;
      o.runs = kRuns;
      benchmark::DoNotOptimize(harness::RunMonteCarlo(s, o));
    }
    seconds = Since(t0);
  }
  Seconds()["baseline " + name] = seconds;
  state.counters["seconds"] = seconds;
  state.counters["runs_per_s"] = axis.values.size() * kRuns / seconds;
  state.SetLabel(name + ", 11 x RunMonteCarlo, no journal");
}

// The sweep as `geoloc sweep` runs it, journal directory included.
void BM_Sweep(benchmark::State& state) {
  const std::string name = Name(static_cast<int>(state.range(0)));
  const std::vector<harness::SweepAxis> axes = {harness::ParseVary("sensors.sigma_px=0:5:0.5")};
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("geoloc_sweep_bench_" + std::to_string(::getpid())))
                              .string();
  double seconds = 0.0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    harness::StudyOptions o;
    o.runs = kRuns;
    o.journal_dir = dir;
    const auto t0 = std::chrono::steady_clock::now();
    const harness::StudyResult r = harness::RunStudy(
        Paper(name), kSets, axes, harness::GridPoints(axes, harness::SourceMode::kSynthetic), o);
    benchmark::DoNotOptimize(harness::StudyCsv(r));
    seconds = Since(t0);
    harness::RemoveStudyJournal(dir);
  }
  const double baseline = Seconds()["baseline " + name];
  Seconds()["sweep " + name] = seconds;
  state.counters["seconds"] = seconds;
  state.counters["runs_per_s"] = 11.0 * kRuns / seconds;
  state.counters["ratio_to_baseline"] = baseline > 0 ? seconds / baseline : 0.0;
  state.SetLabel(name + ", 11 points x 200 runs, paper + joint");
}

// Where a loiter run's time goes: ms per run on one thread, by method set.
void BM_LoiterRunCost(benchmark::State& state) {
  static const char* const kMethods[] = {"[usual]", "[paper]", "[paper,joint]"};
  const std::string methods = kMethods[state.range(0)];
  const scenes::Scenario s =
      scenes::LoadScenario(Paper("loiter"), {"estimator.methods=" + methods});
  constexpr int kN = 40;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kN; ++i) benchmark::DoNotOptimize(harness::RunSynthetic(s, 1, i));
    seconds = Since(t0);
  }
  state.counters["ms_per_run"] = 1000.0 * seconds / kN;
  state.SetLabel("loiter, methods " + methods + ", one thread");
}

// The camera model's share of a synthetic run: the GOI's and the target's
// truth pixels of every frame of the paper's loiter, projected and
// undistorted, one OpenCV call per point (how the synthetic source and
// CollectObservations would call it one point at a time: the baseline) and
// one call for all (ProjectAll, NormalizedFromPixels: as used). Same pixels.
struct CameraWork {
  scenes::CameraModel camera;
  std::vector<Eigen::Vector3d> p_in_camera;
};

const CameraWork& LoiterCameraWork() {
  static const CameraWork work = [] {
    const scenes::Scenario s = scenes::LoadScenario(Paper("loiter"));
    CameraWork w{scenes::CameraModel(s.camera.intrinsics), {}};
    const scenes::Trajectory trajectory(s.flight);
    const Eigen::Matrix3d R_body_from_camera = scenes::BodyFromCamera(s.camera);
    for (int k = 0; k < scenes::FrameCount(s); ++k) {
      const geometry::Rigid3d nav_from_camera =
          scenes::NavFromCamera(trajectory.At(scenes::FrameTime(s, k)), R_body_from_camera);
      w.p_in_camera.push_back(nav_from_camera.InverseApply(s.goi.p_in_nav));
      w.p_in_camera.push_back(nav_from_camera.InverseApply(s.target.p_in_nav));
    }
    return w;
  }();
  return work;
}

void BM_CameraPerPoint(benchmark::State& state) {
  const CameraWork& w = LoiterCameraWork();
  for (auto _ : state) {
    double sum = 0.0;
    for (const Eigen::Vector3d& p : w.p_in_camera) {
      if (const auto px = w.camera.Project(p)) sum += w.camera.NormalizedFromPixel(*px).x();
    }
    benchmark::DoNotOptimize(sum);
  }
  state.counters["points"] = static_cast<double>(w.p_in_camera.size());
  state.SetLabel("loiter frames, Project + NormalizedFromPixel per point (before)");
}

void BM_CameraBatched(benchmark::State& state) {
  const CameraWork& w = LoiterCameraWork();
  for (auto _ : state) {
    std::vector<Eigen::Vector2d> pixels;
    for (const auto& px : w.camera.ProjectAll(w.p_in_camera)) {
      if (px) pixels.push_back(*px);
    }
    double sum = 0.0;
    for (const Eigen::Vector2d& xy : w.camera.NormalizedFromPixels(pixels)) sum += xy.x();
    benchmark::DoNotOptimize(sum);
  }
  state.counters["points"] = static_cast<double>(w.p_in_camera.size());
  state.SetLabel("loiter frames, ProjectAll + NormalizedFromPixels (now)");
}

BENCHMARK(BM_CameraPerPoint)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_CameraBatched)->Unit(benchmark::kMillisecond)->MinTime(0.5);
BENCHMARK(BM_Baseline)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_Sweep)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_LoiterRunCost)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

// Keeps the camera benchmarks' CPU time per iteration for their ratio.
class CameraRatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.benchmark_name();
      if (name.find("BM_CameraPerPoint") == 0) per_point_ms = r.GetAdjustedCPUTime();
      if (name.find("BM_CameraBatched") == 0) batched_ms = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double per_point_ms = 0.0, batched_ms = 0.0;
};

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  CameraRatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (reporter.per_point_ms > 0 && reporter.batched_ms > 0) {
    std::printf(
        "\ncamera model over a loiter's frames: batched %.3f ms, per point %.3f ms (the "
        "baseline); ratio %.3f\n",
        reporter.batched_ms, reporter.per_point_ms, reporter.batched_ms / reporter.per_point_ms);
  }
  std::map<std::string, double>& s = Seconds();
  if (s.count("sweep overflight") && s.count("sweep loiter")) {
    const double sweep = s["sweep overflight"] + s["sweep loiter"];
    const double base = s["baseline overflight"] + s["baseline loiter"];
    std::printf(
        "\nboth 11-point sweeps of %d runs: %.2f s (overflight %.2f s, loiter %.2f s); the "
        "11 Monte Carlos alone: %.2f s; ratio %.3f; goal: under 15 s on 2 cores: %s\n",
        kRuns, sweep, s["sweep overflight"], s["sweep loiter"], base, base > 0 ? sweep / base : 0.0,
        sweep < 15.0 ? "met" : "NOT met");
  }
  return 0;
}
