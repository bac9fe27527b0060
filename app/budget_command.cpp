// `geoloc budget`: the error budget by cause, one Monte Carlo per noise
// source alone and one with all of them.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "commands.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/study/budget.h"
#include "study_command.h"

namespace geoloc::app {
namespace {

int Run(const StudyArgs& a) {
  StudyCommand c;
  c.name = "budget";
  c.marker = "budget.json";
  c.keep_run_errors = true;  // for the paired ratio
  c.points = [&a](const scenes::Scenario& s) { return harness::BudgetPoints(s, StudyMode(a)); };
  c.write = [&a](const harness::StudyResult& r, const scenes::Scenario& s, const std::string& dir,
                 std::ostream& out) {
    const std::vector<std::string> absent = harness::AbsentSources(s, StudyMode(a));
    nlohmann::json j = harness::StudyJson(r, Provenance());
    j["budget"] = harness::BudgetJson(r, absent);
    const std::string table = harness::BudgetTable(r, absent);
    harness::WriteFileAtomically(dir + "/budget.csv", harness::BudgetCsv(r));
    harness::WriteFileAtomically(
        dir + "/budget.json",
        j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    harness::WriteFileAtomically(dir + "/budget.txt", table);
    harness::WriteFileAtomically(dir + "/report.html", StudyReport(r, j));
    out << table;
    return std::vector<std::string>{"budget.csv", "budget.json", "budget.txt", "report.html"};
  };
  return RunStudyCommand(a, c);
}

}  // namespace

CommandRunner AddBudgetCommand(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "budget", "Error budget: a Monte Carlo per noise source alone, then all together");
  AddStudyOptions(cmd, args.get());
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
