#pragma once
// report.html of `geoloc sweep` and `geoloc budget` (html_report.h), built
// from the study's JSON (StudyJson, with BudgetJson as "budget") so that it
// shows exactly the published figures: the top view of one representative
// run, the error-vs-parameter curves (sweep), the budget's bars (budget),
// the detection statistics of rendered points and the scenario as run (the file after --set).
// Nothing machine-dependent (the JSON's `execution`) goes in: the same
// study gives the same bytes for any thread count or resume.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// One run of a study point, computed again with its observations kept (a
// study keeps no run's track): run `run_index` of the point's Monte Carlo,
// computed by the Monte Carlo's own run (MonteCarloRun: drawn from (seed,
// run_index), a rendered one over the study's render region, the targets
// scored), so its estimates are the study's run's.
struct RepresentativeRun {
  int point = 0;
  std::uint64_t run_index = 0;
  SourceMode mode = SourceMode::kSynthetic;  // kSynthetic or kRendered
  scenes::Scenario scenario;
  Observations observations;
  RunResult result;
  // Why there is no run to show ("" when there is one): the run threw (the
  // study counted it among its failed runs). The report says so instead.
  std::string failure;
};

// `scenario`: the point's (LoadStudyPoints); `options`: the point's Monte
// Carlo options (StudyPointOptions: mode, seed, the renderer's threads,
// joint methods). A run that fails is `failure`, as the study counted it.
// `watch.on_frame` sees every frame as it is observed; when `watch.stop` is
// raised the run stops after the frame in hand and RunInterrupted is thrown.
// Throws as MonteCarloRun's constructor does (scenes::InputError for a
// rendered point without a world, ImagingModuleError).
RepresentativeRun RerunStudyRun(const scenes::Scenario& scenario, const MonteCarloOptions& options,
                                int point, std::uint64_t run_index, const RunWatch& watch = {});

// The quantities the curves and bars show, in order: horizontal_m, up_m,
// h_m, yaw_bias_deg (a method lacking one has no curve for it).
const std::vector<std::string>& StudyReportQuantities();

// The page. `study`: the study's JSON as written (sweep.json / budget.json).
std::string StudyReportHtml(const nlohmann::json& study, const RepresentativeRun& run);

}  // namespace geoloc::harness
