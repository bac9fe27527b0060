#pragma once
// One run of a Monte Carlo, as RunMonteCarlo computes it: run i draws from
// (seed, i) and nothing else, so any process computes the same record for
// it. The ranks of a distributed study (run_distributor.h) compute their
// runs with this, rank 0 with RunMonteCarlo, through the same code.
#include <memory>

#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct ImagingModule;

class MonteCarloRun {
 public:
  // Uses options.mode, seed, threads (the renderer's, rendered runs) and
  // joint_methods. Throws scenes::InputError for a rendered study of a
  // scenario without a world, ImagingModuleError when a rendered study
  // cannot load the image module.
  MonteCarloRun(const scenes::Scenario& scenario, const MonteCarloOptions& options);
  // Run `run_index`; whatever it throws becomes a failed record (a counted
  // outcome), so this never throws.
  RunRecord operator()(int run_index) const;
  bool rendered() const { return rendered_; }

 private:
  scenes::Scenario scenario_;
  scenes::Scenario rendered_scenario_;  // with the study's render region resolved
  MonteCarloOptions options_;
  bool rendered_ = false;
  const ImagingModule* imaging_ = nullptr;
};

}  // namespace geoloc::harness
