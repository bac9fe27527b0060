#pragma once
// report.html of `geoloc sweep` and `geoloc budget` (html_report.h), built
// from the study's JSON (StudyJson, with BudgetJson as "budget") so that it
// shows exactly the published figures: the top view of one representative
// run, the error-vs-parameter curves (sweep), the budget's bars (budget),
// the detection statistics of rendered points and the resolved scenario.
// Nothing machine-dependent (the JSON's `execution`) goes in: the same
// study gives the same bytes for any thread count or resume.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// One run of a study point, computed again with its observations kept (a
// study keeps no run's track): run `run_index` of the point's Monte Carlo,
// drawn from (seed, run_index) as the study drew it, so its estimates are
// the study's run's.
struct RepresentativeRun {
  int point = 0;
  std::uint64_t run_index = 0;
  std::string mode;  // "synthetic" or "rendered"
  scenes::Scenario scenario;
  Observations observations;
  RunResult result;
  // Why there is no run to show ("" when there is one): the run threw (the
  // study counted it among its failed runs). The report says so instead.
  std::string failure;
};

// `scenario`: the point's (LoadStudyPoints); `threads`: the renderer's
// (rendered mode; 0 = all cores). Throws as RunMonteCarlo's runs do
// (scenes::InputError for a bad scenario or option).
RepresentativeRun RerunStudyRun(const scenes::Scenario& scenario, const std::string& mode,
                                int point, std::uint64_t seed, std::uint64_t run_index, int threads,
                                const JointMethodOptions& joint_methods = {});

// The quantities the curves and bars show, in order: horizontal_m, up_m,
// h_m, yaw_bias_deg (a method lacking one has no curve for it).
const std::vector<std::string>& StudyReportQuantities();

// The page. `study`: the study's JSON as written (sweep.json / budget.json).
std::string StudyReportHtml(const nlohmann::json& study, const RepresentativeRun& run);

}  // namespace geoloc::harness
