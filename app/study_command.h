#pragma once
// What `geoloc sweep` and `geoloc budget` share: the options, claiming the
// outputs and the journal before any run, progress, the interrupt, and
// publishing --out as one unit.
#include <CLI/CLI.hpp>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "commands.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::app {

struct StudyArgs {
  std::string scenario_path;
  std::string out_dir;
  std::string journal_dir;         // "" = beside --out: OUT.journal
  std::string mode = "synthetic";  // --mode, as typed (CLI11 checks the name): StudyMode
  ScenarioOverrides overrides;
  harness::StudyOptions options;
  bool resume = false;
  bool no_journal = false;
  bool plan = false;  // --plan: check and list the points, run nothing
};

// The study's source mode, --mode's enumerator.
inline harness::SourceMode StudyMode(const StudyArgs& a) {
  return *harness::SourceModeFromName(a.mode);
}

// Adds the options both commands take to `cmd`.
void AddStudyOptions(CLI::App* cmd, StudyArgs* args);

struct StudyCommand {
  std::string name;    // "sweep", "budget": in messages
  std::string marker;  // the file that marks --out as geoloc's ("sweep.json")
  std::vector<harness::SweepAxis> axes;
  bool keep_run_errors = false;  // StudyOptions::keep_run_errors
  // The points, from the scenario the --set made.
  std::function<std::vector<harness::StudyPoint>(const scenes::Scenario&)> points;
  // Writes the outputs into `dir` (the staging directory) and prints the
  // tables on `out`; returns the names of the files written.
  std::function<std::vector<std::string>(const harness::StudyResult&, const scenes::Scenario&,
                                         const std::string& dir, std::ostream& out)>
      write;
};

// Runs the study: exit codes of exit_codes.h.
int RunStudyCommand(const StudyArgs& args, const StudyCommand& command);

// The provenance every study output carries.
harness::StudyProvenance Provenance();

// report.html of a finished study from its JSON (`study`, as written): the
// top view shows run 0 of point 0, computed again (harness/study_report.h).
std::string StudyReport(const harness::StudyResult& result, const nlohmann::json& study);

}  // namespace geoloc::app
