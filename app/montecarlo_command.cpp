#include <zlib.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/harness/montecarlo/report.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/scenario_path.h"
#include "interrupt.h"
#include "progress.h"
#include "study_session.h"

namespace geoloc::app {
namespace {

struct MonteCarloArgs {
  std::string scenario_path, json_path, csv_path, journal_path;
  ScenarioOverrides overrides;
  harness::MonteCarloOptions options;  // its mode: --mode, set by the runner below
  std::string mode = "synthetic";      // --mode, as typed (CLI11 checks the name)
  bool resume = false;
  bool no_journal = false;
};

// What a journal must match to be resumed: the scenario's bytes, every
// override, the seed and the mode (not --runs: a study may be extended).
nlohmann::json StudyKey(const MonteCarloArgs& a) {
  const std::string text =
      scenes::ReadInputFile(a.scenario_path, scenes::kMaxScenarioBytes, "scenario file");
  char crc[16];
  std::snprintf(
      crc, sizeof crc, "%08lx",
      crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
  return {{"command", "montecarlo"},
          {"scenario_crc32", crc},
          {"overrides", a.overrides.All()},
          {"seed", a.options.seed},
          {"mode", harness::SourceModeName(a.options.mode)}};
}

// Where the journal goes unless --journal says: beside the first output.
std::string JournalPath(const MonteCarloArgs& a) {
  if (a.no_journal) return "";
  if (!a.journal_path.empty()) return a.journal_path;
  if (!a.json_path.empty()) return a.json_path + ".journal";
  if (!a.csv_path.empty()) return a.csv_path + ".journal";
  return "";
}

std::string ResumeCommand(const MonteCarloArgs& a) {
  return CommandLine() + (a.resume ? "" : " --resume");
}

// A rank other than 0 of an MPI job: computes the runs rank 0 hands out,
// from the same scenario and options; writes nothing.
int ServeRuns(const MonteCarloArgs& a, StudySession& session) {
  return session.Serve(
      [&a] {
        const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
        if (const std::string bad = a.options.Check(); !bad.empty()) {
          throw scenes::InputError(bad);
        }
        const auto run = std::make_shared<const harness::MonteCarloRun>(scenario, a.options);
        RankPlan plan;
        plan.compute = [run](int, int i) { return (*run)(i); };
        plan.slots = run->rendered() ? 1 : ResolvedThreads(a.options.threads);
        return plan;
      },
      InstallInterruptHandler());
}

int Run(const MonteCarloArgs& a) {
  StudySession session("geoloc montecarlo");
  if (!session.coordinator()) return ServeRuns(a, session);
  const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
  if (const std::string bad = a.options.Check(); !bad.empty()) {
    std::cerr << "geoloc montecarlo: " << bad << "\n";
    return kExitBadInput;
  }
  // Outputs are claimed before any run: a wrong path fails now, not after
  // the study, and no output may overwrite an input.
  const std::vector<std::string> inputs = scenes::ScenarioInputPaths(a.scenario_path, scenario);
  harness::MonteCarloOptions options = a.options;
  options.journal_path = JournalPath(a);
  std::optional<harness::StagedFile> json_out, csv_out;
  for (const auto& [path, option] : {std::pair{a.json_path, "--json"},
                                     {a.csv_path, "--csv"},
                                     {options.journal_path, "--journal"}}) {
    if (!path.empty()) harness::RefuseOverwritingInputs(path, inputs, option);
  }
  if (!a.json_path.empty() && a.json_path == a.csv_path) {
    std::cerr << "geoloc montecarlo: --json and --csv name the same file " << a.json_path << "\n";
    return kExitBadInput;
  }
  if (!a.json_path.empty()) json_out.emplace(a.json_path, "--json");
  if (!a.csv_path.empty()) csv_out.emplace(a.csv_path, "--csv");
  if (a.resume && options.journal_path.empty()) {
    std::cerr << "geoloc montecarlo: --resume needs a journal: give --json, --csv or --journal "
                 "as in the interrupted run\n";
    return kExitBadInput;
  }
  options.study = StudyKey(a);
  options.resume = a.resume;
  options.stop = InstallInterruptHandler();
  options.distributor = session.distributor();
  if (!options.journal_path.empty()) {  // from here on, Ctrl-C loses nothing
    std::cerr << "geoloc montecarlo: journal " << options.journal_path
              << (a.resume ? " (resuming)" : "") << "\n";
  }

  Progress progress(options.runs, "runs");
  options.on_run = [&progress](int done) { progress.Update(done); };
  harness::MonteCarloResult result;
  try {
    result = harness::RunMonteCarlo(scenario, options);
  } catch (const harness::DistributedError& e) {
    std::cerr << "geoloc montecarlo: " << e.what() << "; ";
    if (options.journal_path.empty()) {
      std::cerr << "no journal was kept, so nothing can be resumed\n";
    } else {
      std::cerr << "every finished run is in " << options.journal_path
                << "; resume with: " << ResumeCommand(a) << "\n";
    }
    return kExitRankFailed;
  }
  if (result.journal_dropped > 0) {
    std::cerr << "geoloc montecarlo: " << result.journal_dropped
              << " damaged journal record(s) dropped and recomputed\n";
  }
  if (!options.journal_path.empty()) {  // what the journal saved
    std::cerr << "geoloc montecarlo: computed " << result.runs_computed << " run(s), reused "
              << result.runs_resumed << " from the journal\n";
  }
  if (result.interrupted) {
    std::cerr << "geoloc montecarlo: interrupted after " << result.runs_finished << " of "
              << options.runs << " runs; ";
    if (options.journal_path.empty()) {
      std::cerr << "no journal was kept (give --json, --csv or --journal to keep one), so "
                   "nothing can be resumed\n";
    } else {
      std::cerr << "the finished runs are in " << options.journal_path
                << "; resume with: " << ResumeCommand(a) << "\n";
    }
    return kExitInterrupted;
  }
  harness::PrintMonteCarloTables(std::cout, result);
  std::cout << "(" << result.seconds << " s)\n";
  for (const auto& [cause, count] : result.run_failures) {
    std::cout << "runs failed: " << cause << " x" << count << "\n";
  }
  for (const std::string& m : result.run_failure_messages) std::cout << "  " << m << "\n";
  const auto dump = [](const nlohmann::json& j) {
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  };
  if (json_out) {
    json_out->Commit(dump(harness::ToJson(result, scenario)));
    std::cout << "wrote " << a.json_path << "\n";
  }
  if (csv_out) {
    csv_out->Commit(harness::RunsCsv(result));
    std::cout << "wrote " << a.csv_path << "\n";
  }
  if (!options.journal_path.empty() && (json_out || csv_out)) {
    // The outputs hold everything the journal did.
    std::remove(options.journal_path.c_str());
  }
  bool any = false;
  for (const auto& m : result.methods) any = any || m.succeeded > 0;
  if (!any) {
    std::cerr << "geoloc montecarlo: every run failed (see the failure counts above)\n";
    return kExitEstimation;
  }
  return kExitOk;
}

}  // namespace

CommandRunner AddMonteCarloCommand(CLI::App& app) {
  auto args = std::make_shared<MonteCarloArgs>();
  CLI::App* cmd = app.add_subcommand(
      "montecarlo", "Monte Carlo of one scenario, synthetic or rendered: Tables II-V of the paper");
  cmd->add_option("scenario", args->scenario_path, "Scenario YAML file")->required();
  cmd->add_option("--runs", args->options.runs, "Monte Carlo runs")
      ->check(CLI::Range(1, harness::kMaxMonteCarloRuns))
      ->capture_default_str();
  cmd->add_option("--seed", args->options.seed, "Base seed; run i draws from (seed, i)")
      ->check(NonNegativeInteger())
      ->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--mode", args->mode,
                  "synthetic (analytic projection + pixel noise) or rendered (render + AprilTag)")
      ->check(CLI::IsMember({"synthetic", "rendered"}))
      ->capture_default_str();
  cmd->add_option("--json", args->json_path, "Write the figures as JSON to this file");
  cmd->add_option("--csv", args->csv_path, "Write one line per run (errors, outcome) to this file");
  cmd->add_option("--journal", args->journal_path,
                  "Journal of finished runs (default: beside --json, else --csv: FILE.journal)");
  cmd->add_flag("--resume", args->resume,
                "Continue an interrupted study from its journal: finished runs are reused");
  cmd->add_flag("--no-journal", args->no_journal, "Keep no journal (an interrupt loses the runs)");
  args->overrides.AddTo(cmd);
  return [cmd, args]() {
    if (!cmd->parsed()) return -1;
    args->options.mode = *harness::SourceModeFromName(args->mode);
    return Run(*args);
  };
}

}  // namespace geoloc::app
