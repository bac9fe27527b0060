// geoloc: the command-line front end of the Geoloc testbed.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "geoloc/harness/atomic_file.h"
#include "geoloc/harness/monte_carlo.h"
#include "geoloc/harness/report.h"
#include "geoloc/scenes/scenario_loader.h"

namespace {

int RunMonteCarloCommand(const std::string& scenario_path, const std::vector<std::string>& sets,
                         const geoloc::harness::MonteCarloOptions& options,
                         const std::string& json_path, const std::string& csv_path) {
  const geoloc::scenes::Scenario scenario = geoloc::scenes::LoadScenario(scenario_path, sets);
  if (const std::string bad = options.Check(); !bad.empty()) {
    std::cerr << "geoloc montecarlo: " << bad << "\n";
    return 2;
  }
  const geoloc::harness::MonteCarloResult result =
      geoloc::harness::RunMonteCarlo(scenario, options);
  geoloc::harness::PrintMonteCarloTables(std::cout, result);
  std::cout << "(" << result.seconds << " s)\n";
  if (!json_path.empty()) {
    geoloc::harness::WriteFileAtomically(json_path,
                                         geoloc::harness::ToJson(result, scenario).dump(2) + "\n");
    std::cout << "wrote " << json_path << "\n";
  }
  if (!csv_path.empty()) {
    geoloc::harness::WriteFileAtomically(csv_path, geoloc::harness::RunsCsv(result));
    std::cout << "wrote " << csv_path << "\n";
  }
  if (result.paper.succeeded == 0 && result.usual.succeeded == 0) {
    std::cerr << "geoloc montecarlo: every run failed (see the failure counts above)\n";
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Geoloc: end-to-end validation of UAV target geolocation (Zhang et al. 2018)"};
  app.require_subcommand(1);

  std::string scenario_path, json_path, csv_path;
  std::vector<std::string> sets;
  geoloc::harness::MonteCarloOptions mc;
  CLI::App* montecarlo =
      app.add_subcommand("montecarlo", "Synthetic Monte Carlo: Tables II-V of the paper");
  montecarlo->add_option("scenario", scenario_path, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  montecarlo->add_option("--runs", mc.runs, "Monte Carlo runs")->capture_default_str();
  montecarlo->add_option("--seed", mc.seed, "Base seed; run i draws from (seed, i)")
      ->capture_default_str();
  montecarlo->add_option("--threads", mc.threads, "Worker threads (0 = all cores)")
      ->capture_default_str();
  montecarlo->add_option("--json", json_path, "Write the figures as JSON to this file");
  montecarlo->add_option("--csv", csv_path,
                         "Write one line per run (errors, outcome) to this file");
  montecarlo->add_option("--set", sets, "Override a scenario field: path.to.key=value")->take_all();

  CLI11_PARSE(app, argc, argv);
  try {
    if (montecarlo->parsed())
      return RunMonteCarloCommand(scenario_path, sets, mc, json_path, csv_path);
  } catch (const std::exception& e) {
    std::cerr << "geoloc: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
