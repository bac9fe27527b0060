// Scale-out of the studies over MPI ranks (docs/distributed.md):
// the figures its model is made of, and the strong scaling on this machine.
//  * BM_Mpirun/ranks:K: `mpirun -n K geoloc montecarlo` of a short rendered
//    study (the bundled tag overflight at 1 spp and 2 Hz, kRenderedRuns
//    runs, 1 thread a rank): wall time from the launch to the outputs
//    (runs_per_s) and the study's own seconds as rank 0 prints them
//    (study_runs_per_s: without mpirun's and MPI's start-up).
//  * BM_RunCost/mode: one run of a synthetic (the paper's overflight, methods
//    usual, paper, joint) and of the rendered study, 1 thread: t_run.
//  * BM_CoordinatorRecord: rank 0's serial work for each run another rank
//    computed: its record's text parsed, read back and journaled: t_record.
// After the table: the 2-rank throughput over 1 rank's, both measured here
// (the goal is >= 1.8 on a quiet 2-core machine), and the load average.
//   ./build/release/bench/mpi_scaling_bench
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

using namespace geoloc;
namespace fs = std::filesystem;

constexpr int kRenderedRuns = 96;
const char* const kLight[] = {"render.spp=1", "camera.frame_rate_hz=2"};

std::string Tags() { return std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml"; }
std::string Paper() { return std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml"; }

std::string Scratch(const std::string& name) {
  return (fs::temp_directory_path() /
          ("geoloc_mpi_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void BM_Mpirun(benchmark::State& state) {
  const std::string mpirun = GEOLOC_MPIEXEC;
  if (mpirun.empty() || mpirun.find("NOTFOUND") != std::string::npos || !GEOLOC_BENCH_HAVE_MPI) {
    state.SkipWithError(
        "geoloc was built without MPI (install openmpi-bin libopenmpi-dev, "
        "configure again)");
    return;
  }
  const int ranks = static_cast<int>(state.range(0));
  const std::string out = Scratch("mpirun");
  std::ostringstream cmd;
  cmd << "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      << "OMPI_MCA_rmaps_base_oversubscribe=1 " << mpirun << " -n " << ranks << " " << GEOLOC_BINARY
      << " montecarlo " << Tags() << " --mode rendered --threads 1 --runs " << kRenderedRuns
      << " --no-journal";
  for (const char* s : kLight) cmd << " --set " << s;
  cmd << " --json " << out << ".json >" << out << ".out 2>" << out << ".log";
  double study_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    fs::remove(out + ".json");
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(cmd.str().c_str());
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc != 0) {
      state.SkipWithError(("mpirun failed; see " + out + ".log").c_str());
      return;
    }
    // Rank 0 prints the study's wall time as "(SECONDS s)".
    std::ifstream in(out + ".out");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::smatch m;
    if (std::regex_search(text, m, std::regex(R"(\(([0-9.e+-]+) s\))"))) {
      study_s += std::stod(m[1]);
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["runs_per_s"] = kRenderedRuns * n / wall_s;
  state.counters["study_runs_per_s"] = study_s > 0 ? kRenderedRuns * n / study_s : 0.0;
  for (const char* ext : {".json", ".out", ".log"}) fs::remove(out + ext);
}
BENCHMARK(BM_Mpirun)
    ->ArgName("ranks")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// A run's cost, one thread: `mode` 0 synthetic, 1 rendered.
void BM_RunCost(benchmark::State& state) {
  const bool rendered = state.range(0) == 1;
  harness::MonteCarloOptions o;
  o.threads = 1;
  o.mode = rendered ? harness::SourceMode::kRendered : harness::SourceMode::kSynthetic;
  const scenes::Scenario scenario =
      rendered ? scenes::LoadScenario(Tags(), {kLight[0], kLight[1]})
               : scenes::LoadScenario(Paper(), {"estimator.methods=[usual,paper,joint]"});
  const harness::MonteCarloRun run(scenario, o);
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(run(i++));
}
BENCHMARK(BM_RunCost)->ArgName("rendered")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Rank 0's serial work per run of another rank: the record's text parsed,
// read back (RunRecordFromJson) and journaled (RunJournal::Append), for a
// rendered run's record (the larger: it carries detection statistics).
void BM_CoordinatorRecord(benchmark::State& state) {
  harness::MonteCarloOptions o;
  o.threads = 1;
  o.mode = harness::SourceMode::kRendered;
  const harness::MonteCarloRun run(scenes::LoadScenario(Tags(), {kLight[0], kLight[1]}), o);
  const std::string text = harness::ToJson(run(0)).dump();
  const std::string path = Scratch("journal");
  fs::remove(path);
  {
    harness::RunJournal journal(path, {{"bench", 1}}, false);
    for (auto _ : state) {
      journal.Append(harness::RunRecordFromJson(nlohmann::json::parse(text)));
    }
  }
  fs::remove(path);
  state.counters["record_bytes"] = static_cast<double>(text.size());
}
BENCHMARK(BM_CoordinatorRecord)->Unit(benchmark::kMicrosecond);

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      for (const char* c : {"runs_per_s", "study_runs_per_s"}) {
        const auto it = run.counters.find(c);
        if (it != run.counters.end()) rate_[run.benchmark_name() + c] = it->second;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto name = [](int ranks) {
      return "BM_Mpirun/ranks:" + std::to_string(ranks) + "/iterations:1/real_time";
    };
    for (const char* c : {"runs_per_s", "study_runs_per_s"}) {
      const std::string one = name(1) + c, two = name(2) + c;
      if (rate_.count(one) && rate_.count(two) && rate_[one] > 0) {
        std::printf("2 ranks / 1 rank, %s: %.2f (goal >= 1.8)\n", c, rate_[two] / rate_[one]);
      }
    }
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    std::printf("load average at the end: %.2f %.2f %.2f on %ld cores\n", load[0], load[1], load[2],
                sysconf(_SC_NPROCESSORS_ONLN));
  }

 private:
  std::map<std::string, double> rate_;
};

}  // namespace

int main(int argc, char** argv) {
  geoloc::harness::ProvideImagingModule(&geoloc::harness::LinkedImagingModule());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("load average at the start: %.2f %.2f %.2f\n", load[0], load[1], load[2]);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
