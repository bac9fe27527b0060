#pragma once
// One run of a Monte Carlo, as RunMonteCarlo computes it: run i draws from
// (seed, i) and nothing else, so any process computes the same record for
// it. The ranks of a distributed study (run_distributor.h) compute their
// runs with this, rank 0 with RunMonteCarlo, through the same code, and
// a study's report.html draws its run 0 with it (study_report.h).
#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>

#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct ImagingModule;

// What a caller watching one run gets of it (the study report's run): the
// observations kept, each frame as it is observed, and a stop flag read
// after every frame.
struct RunWatch {
  Observations* observations = nullptr;  // the run's, when not null
  std::function<void(const FrameObservation&)> on_frame;
  const std::atomic<bool>* stop = nullptr;  // raised: the run throws RunInterrupted
};

// Thrown by a watched run whose stop flag was raised: the one exception a
// run lets through (the caller asked to stop; the run is not a failure).
class RunInterrupted : public std::runtime_error {
 public:
  RunInterrupted() : std::runtime_error("the run was interrupted") {}
};

class MonteCarloRun {
 public:
  // Uses options.mode, seed, threads (the renderer's, rendered runs) and
  // joint_methods. Throws scenes::InputError for a rendered study of a
  // scenario without a world, ImagingModuleError when a rendered study
  // cannot load the image module.
  MonteCarloRun(const scenes::Scenario& scenario, const MonteCarloOptions& options);
  // Run `run_index`; whatever it throws becomes a failed record (a counted
  // outcome), so this never throws.
  RunRecord operator()(int run_index) const { return (*this)(run_index, RunWatch{}); }
  // The same run, watched: the same record, bit for bit. Throws
  // RunInterrupted when watch.stop is raised.
  RunRecord operator()(int run_index, const RunWatch& watch) const;
  bool rendered() const { return rendered_; }

 private:
  // Fills r.result (and r.detection); throws what the run throws.
  void Compute(RunRecord& r, const RunWatch& watch) const;

  scenes::Scenario scenario_;
  scenes::Scenario rendered_scenario_;  // with the study's render region resolved
  MonteCarloOptions options_;
  bool rendered_ = false;
  const ImagingModule* imaging_ = nullptr;
};

}  // namespace geoloc::harness
