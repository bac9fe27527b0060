#include "geoloc/harness/montecarlo/monte_carlo_run.h"

#include <new>
#include <string>
#include <utility>

#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {

MonteCarloRun::MonteCarloRun(const scenes::Scenario& scenario, const MonteCarloOptions& options)
    : scenario_(scenario), rendered_scenario_(scenario), options_(options) {
  options_.on_run = nullptr;
  options_.distributor = nullptr;
  rendered_ = options.mode == SourceMode::kRendered;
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

void MonteCarloRun::Compute(RunRecord& r, const RunWatch& watch) const {
  const bool watched = watch.observations || watch.on_frame || watch.stop;
  if (!rendered_ && scenario_.other_targets.empty() && !watched) {
    r.result = RunSynthetic(scenario_, options_.seed, r.run_index, options_.joint_methods);
    return;
  }
  std::function<void(const FrameObservation&)> on_frame;
  if (watched) {
    on_frame = [&watch](const FrameObservation& f) {
      if (watch.on_frame) watch.on_frame(f);
      if (watch.stop && watch.stop->load()) throw RunInterrupted();
    };
  }
  Observations obs;
  if (rendered_) {
    const std::unique_ptr<ObservationSource> source = imaging_->make_rendered_source(
        rendered_scenario_, options_.seed, r.run_index, options_.threads);
    obs = CollectObservations(scenario_, *source, on_frame);
    r.detection = SummarizeDetections(obs);
  } else {
    // As RunSynthetic: the options checked before the flight is simulated.
    if (const std::string bad = options_.joint_methods.Check(); !bad.empty()) {
      throw scenes::InputError(bad);
    }
    SyntheticObservationSource source(scenario_, options_.seed, r.run_index);
    obs = CollectObservations(scenario_, source, on_frame);
  }
  r.result = EstimateAndScore(scenario_, obs, r.run_index, options_.joint_methods);
  if (!scenario_.other_targets.empty()) {
    // The secondary targets' shots too (MonteCarloResult::targets).
    ScoreTargets(scenario_, obs, r.result, options_.joint_methods, /*per_frame=*/false);
  }
  if (watch.observations) *watch.observations = std::move(obs);
}

RunRecord MonteCarloRun::operator()(int i, const RunWatch& watch) const {
  RunRecord r;
  r.run_index = static_cast<std::uint64_t>(i);
  // A run's failure is a counted outcome, and an exception must never
  // escape a worker thread (std::terminate): only a watched run's
  // RunInterrupted does, which the Monte Carlo's workers never watch for.
  try {
    Compute(r, watch);
    return r;
  } catch (const RunInterrupted&) {
    throw;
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
