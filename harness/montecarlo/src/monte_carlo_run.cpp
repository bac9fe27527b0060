#include "geoloc/harness/montecarlo/monte_carlo_run.h"

#include <new>

#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {

MonteCarloRun::MonteCarloRun(const scenes::Scenario& scenario, const MonteCarloOptions& options)
    : scenario_(scenario), rendered_scenario_(scenario), options_(options) {
  options_.on_run = nullptr;
  options_.distributor = nullptr;
  rendered_ = options.mode == "rendered";
  if (rendered_ && !scenario.has_world) {
    throw scenes::InputError(
        (scenario.source_path.empty() ? std::string("scenario") : scenario.source_path) +
        ": --mode rendered needs a `world:` block with the GOI's and the target's tags "
        "(docs/scenario-format.md); use --mode synthetic for analytic projection");
  }
  // The image module, loaded before the first run: a missing module is the
  // command's error (ImagingModuleError), not a failure of every run.
  if (rendered_) imaging_ = &Imaging();
  rendered_scenario_.render.region = RenderedStudyRegion(scenario);
}

RunRecord MonteCarloRun::operator()(int i) const {
  RunRecord r;
  r.run_index = static_cast<std::uint64_t>(i);
  // A run's failure is a counted outcome, and an exception must never
  // escape a worker thread (std::terminate).
  try {
    if (rendered_) {
      const std::unique_ptr<ObservationSource> source = imaging_->make_rendered_source(
          rendered_scenario_, options_.seed, r.run_index, options_.threads);
      const Observations obs = CollectObservations(scenario_, *source);
      r.detection = SummarizeDetections(obs);
      r.result = EstimateAndScore(scenario_, obs, r.run_index, options_.joint_methods);
      if (!scenario_.other_targets.empty()) {
        ScoreTargets(scenario_, obs, r.result, options_.joint_methods, /*per_frame=*/false);
      }
    } else if (!scenario_.other_targets.empty()) {
      // The secondary targets' shots too (MonteCarloResult::targets).
      SyntheticObservationSource source(scenario_, options_.seed, r.run_index);
      const Observations obs = CollectObservations(scenario_, source);
      r.result = EstimateAndScore(scenario_, obs, r.run_index, options_.joint_methods);
      ScoreTargets(scenario_, obs, r.result, options_.joint_methods, /*per_frame=*/false);
    } else {
      r.result = RunSynthetic(scenario_, options_.seed, r.run_index, options_.joint_methods);
    }
    return r;
  } catch (const scenes::InputError& e) {
    r.failure_cause = "bad_input";
    r.failure_message = e.what();
  } catch (const std::bad_alloc&) {
    r.failure_cause = "out_of_memory";
    r.failure_message = "out of memory";
  } catch (const std::exception& e) {
    r.failure_cause = "internal_error";
    r.failure_message = e.what();
  } catch (...) {
    r.failure_cause = "internal_error";
    r.failure_message = "unknown exception";
  }
  r.failed = true;
  r.result = RunResult{};
  return r;
}

}  // namespace geoloc::harness
