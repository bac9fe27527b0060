// `geoloc sweep`: one Monte Carlo per point of a grid of scenario values.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "commands.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/study/sweep.h"
#include "study_command.h"

namespace geoloc::app {
namespace {

struct SweepArgs {
  StudyArgs study;
  std::vector<std::string> vary;  // --vary, as typed
};

int Run(const SweepArgs& a) {
  std::vector<harness::SweepAxis> axes;
  for (const std::string& v : a.vary) axes.push_back(harness::ParseVary(v));
  // The grid is checked (keys once, size) before anything is loaded.
  harness::GridPoints(axes, StudyMode(a.study));
  StudyCommand c;
  c.name = "sweep";
  c.marker = "sweep.json";
  c.axes = axes;
  c.points = [&axes, &a](const scenes::Scenario&) {
    return harness::GridPoints(axes, StudyMode(a.study));
  };
  c.write = [](const harness::StudyResult& r, const scenes::Scenario&, const std::string& dir,
               std::ostream& out) {
    const nlohmann::json j = harness::StudyJson(r, Provenance());
    harness::WriteFileAtomically(dir + "/sweep.csv", harness::StudyCsv(r));
    harness::WriteFileAtomically(
        dir + "/sweep.json",
        j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    harness::WriteFileAtomically(dir + "/report.html", StudyReport(r, j));
    out << harness::StudyTable(r);
    return std::vector<std::string>{"sweep.csv", "sweep.json", "report.html"};
  };
  return RunStudyCommand(a.study, c);
}

}  // namespace

CommandRunner AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Accuracy study: a Monte Carlo at every point of a grid of scenario values");
  AddStudyOptions(cmd, &args->study);
  cmd->add_option("--vary", args->vary,
                  "KEY=V1,V2,... or KEY=START:STOP:STEP; K1+K2=... moves keys together; "
                  "two --vary make a grid")
      ->required()
      ->take_all();
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
