#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "geoloc/harness/atomic_file.h"
#include "geoloc/harness/monte_carlo.h"
#include "geoloc/harness/report.h"
#include "geoloc/scenes/scenario_loader.h"
#include "progress.h"

namespace geoloc::app {
namespace {

struct MonteCarloArgs {
  std::string scenario_path, json_path, csv_path;
  ScenarioOverrides overrides;
  harness::MonteCarloOptions options;
};

int Run(const MonteCarloArgs& a) {
  const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
  if (const std::string bad = a.options.Check(); !bad.empty()) {
    std::cerr << "geoloc montecarlo: " << bad << "\n";
    return 2;
  }
  harness::MonteCarloOptions options = a.options;
  Progress progress(options.runs, "runs");
  options.on_run = [&progress](int done) { progress.Update(done); };
  const harness::MonteCarloResult result = harness::RunMonteCarlo(scenario, options);
  harness::PrintMonteCarloTables(std::cout, result);
  std::cout << "(" << result.seconds << " s)\n";
  if (!a.json_path.empty()) {
    harness::WriteFileAtomically(a.json_path, harness::ToJson(result, scenario).dump(2) + "\n");
    std::cout << "wrote " << a.json_path << "\n";
  }
  if (!a.csv_path.empty()) {
    harness::WriteFileAtomically(a.csv_path, harness::RunsCsv(result));
    std::cout << "wrote " << a.csv_path << "\n";
  }
  bool any = false;
  for (const auto& m : result.methods) any = any || m.succeeded > 0;
  if (!any) {
    std::cerr << "geoloc montecarlo: every run failed (see the failure counts above)\n";
    return 3;
  }
  return 0;
}

}  // namespace

CommandRunner AddMonteCarloCommand(CLI::App& app) {
  auto args = std::make_shared<MonteCarloArgs>();
  CLI::App* cmd =
      app.add_subcommand("montecarlo", "Synthetic Monte Carlo: Tables II-V of the paper");
  cmd->add_option("scenario", args->scenario_path, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--runs", args->options.runs, "Monte Carlo runs")->capture_default_str();
  cmd->add_option("--seed", args->options.seed, "Base seed; run i draws from (seed, i)")
      ->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--mode", args->options.mode,
                  "synthetic (analytic projection + pixel noise) or rendered (render + AprilTag)")
      ->check(CLI::IsMember({"synthetic", "rendered"}))
      ->capture_default_str();
  cmd->add_option("--json", args->json_path, "Write the figures as JSON to this file");
  cmd->add_option("--csv", args->csv_path, "Write one line per run (errors, outcome) to this file");
  args->overrides.AddTo(cmd);
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
