// `geoloc scenario check SCENARIO`: the resolved scenario and whether its
// geometry can work (harness/feasibility.h); `geoloc scenario new
// --template NAME [--out FILE]`: a commented starting file.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "data_files.h"
#include "exit_codes.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/scenario_printer.h"
#include "scenario_templates.h"

namespace geoloc::app {
namespace {

struct CheckArgs {
  std::string scenario;
  std::string mode = "auto";
  ScenarioOverrides overrides;
};

struct NewArgs {
  std::string name;
  std::string out;  // "" = stdout
};

int RunCheck(const CheckArgs& a) {
  const scenes::Scenario s = scenes::LoadScenario(a.scenario, a.overrides.All());
  // CLI11 checked the name.
  const bool rendered = harness::ResolveSourceMode(*harness::SourceModeFromName(a.mode),
                                                   s.has_world) == harness::SourceMode::kRendered;
  if (rendered && !s.has_world) {
    throw scenes::InputError(a.scenario +
                             ": --mode rendered needs a world: block (tags to detect); use "
                             "--mode synthetic or add world.tags");
  }
  // A heightmap is read (through the image module: GDAL) so that a bad file or
  // a tag off the terrain is refused here as `geoloc run` would refuse it.
  if (s.has_world) harness::ScenarioTerrain(s);
  const harness::FeasibilityReport report = harness::AnalyzeFeasibility(s, rendered);
  std::cout << "# " << a.scenario << "\n"
            << scenes::PrintResolvedScenario(s) << "\n# feasibility\n"
            << harness::FormatFeasibility(report);
  for (const harness::FeasibilityWarning& w : report.warnings) {
    std::cerr << "geoloc scenario check: " << (w.fatal ? "error" : "warning") << ": " << a.scenario
              << ": " << w.subject << ": " << w.message << "\n";
  }
  return report.Feasible() ? kExitOk : kExitInfeasible;
}

int RunNew(const NewArgs& a) {
  std::string file;
  for (const auto& [name, path] : ScenarioTemplates()) {
    if (name == a.name) file = DataFile(path);
  }
  const std::string text = scenes::ReadInputFile(file, scenes::kMaxScenarioBytes, "template");
  if (a.out.empty()) {
    std::cout << text;
    return kExitOk;
  }
  harness::StagedFile out(a.out, "--out");
  out.Commit(text);
  std::cerr << "geoloc scenario new: wrote " << a.out << "; check it with: geoloc scenario check "
            << a.out << "\n";
  return kExitOk;
}

}  // namespace

CommandRunner AddScenarioCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("scenario", "Check a scenario, or start one from a template");
  cmd->require_subcommand(1);

  auto check = std::make_shared<CheckArgs>();
  CLI::App* c = cmd->add_subcommand(
      "check",
      "Print the resolved scenario and whether it can work: per object the frames in view, the "
      "pixel size and detectability, the stereo pairs; exits 8 when it cannot");
  c->add_option("scenario", check->scenario, "Scenario YAML file")->required();
  c->add_option("--mode", check->mode,
                "Judge for the rendered mode (tags detected) or the synthetic one; auto: rendered "
                "for a scenario with a world:")
      ->check(CLI::IsMember(
          harness::SourceModeNames({harness::SourceMode::kAuto, harness::SourceMode::kRendered,
                                    harness::SourceMode::kSynthetic})));
  check->overrides.AddTo(c);

  auto created = std::make_shared<NewArgs>();
  std::vector<std::string> names;
  for (const auto& t : ScenarioTemplates()) names.push_back(t.first);
  CLI::App* n = cmd->add_subcommand("new", "Write a commented starting scenario from a template");
  n->add_option("--template", created->name, "Which template")
      ->required()
      ->check(CLI::IsMember(names));
  n->add_option("--out", created->out, "Write to FILE instead of stdout");

  return [c, n, check, created]() {
    if (c->parsed()) return RunCheck(*check);
    if (n->parsed()) return RunNew(*created);
    return -1;
  };
}

}  // namespace geoloc::app
