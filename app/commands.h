#pragma once
// Each geoloc subcommand registers itself on the CLI11 app and returns the
// function that runs it once parsed. One file per command.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace geoloc::app {

using CommandRunner = std::function<int()>;

// The command line as typed (main sets it), for "resume with: ..." hints.
inline std::string& CommandLine() {
  static std::string line;
  return line;
}

// A seed or count given on the command line: digits only, so "-1" is an
// error instead of wrapping to 2^64 - 1.
inline CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
          return "must be a non-negative integer (got '" + text + "')";
        }
        return "";
      },
      "UINT");
}

// The scenario overrides every command takes: --set path=value (any field)
// and --renderer (the image backend, `renderer:` in the file).
struct ScenarioOverrides {
  std::vector<std::string> sets;
  std::string renderer;  // "" = the scenario's
  void AddTo(CLI::App* cmd) {
    cmd->add_option("--set", sets, "Override a scenario field: path.to.key=value")->take_all();
    cmd->add_option("--renderer", renderer, "Image backend (overrides the scenario's renderer:)")
        ->check(CLI::IsMember({"embree", "osmesa"}));
  }
  std::vector<std::string> All() const {
    std::vector<std::string> all = sets;
    if (!renderer.empty()) all.push_back("renderer=" + renderer);
    return all;
  }
};

// `geoloc montecarlo`: the synthetic Monte Carlo (Tables II-V).
CommandRunner AddMonteCarloCommand(CLI::App& app);

// `geoloc sweep`: a Monte Carlo at every point of a grid of scenario values.
CommandRunner AddSweepCommand(CLI::App& app);

// `geoloc budget`: a Monte Carlo per noise source alone, then all together.
CommandRunner AddBudgetCommand(CLI::App& app);

// `geoloc run`: one flight end to end, with its output files.
CommandRunner AddRunCommand(CLI::App& app);

// `geoloc estimate`: a recorded flight dataset end to end, with run's outputs.
CommandRunner AddEstimateCommand(CLI::App& app);

// `geoloc render`: a scenario's camera frames as PNGs with JSON sidecars.
CommandRunner AddRenderCommand(CLI::App& app);

// `geoloc scenario check | new`: a scenario's feasibility, and templates.
CommandRunner AddScenarioCommand(CLI::App& app);

// `geoloc check`: detections on rendered tags against the analytic pixels,
// and with --backends the two image backends against each other.
CommandRunner AddCheckCommand(CLI::App& app);

}  // namespace geoloc::app
