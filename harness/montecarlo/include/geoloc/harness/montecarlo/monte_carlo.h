#pragma once
// Monte Carlo over synthetic runs, in parallel, deterministic: run i always
// uses generator (seed, i) and results are gathered by index, so the figures
// are the same for any thread count.
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geoloc/estimator/consistency.h"
#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/evaluation/statistics.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

class RunDistributor;

struct MonteCarloOptions {
  int runs = 100;          // Monte Carlo runs (the paper: 100)
  std::uint64_t seed = 1;  // base seed; run i draws from (seed, i)
  int threads = 0;         // worker threads; 0 = all cores
  // kSynthetic: analytic projection, runs in parallel; kRendered: every
  // frame rendered and detected, runs one after another with the renderer
  // on `threads` cores (frames are parallel inside a run). No other mode.
  SourceMode mode = SourceMode::kSynthetic;
  // If set, called with the number of runs finished after each run (from
  // the worker threads in synthetic mode; the callee serialises). Runs read
  // back from the journal count as finished.
  std::function<void(int done)> on_run;
  // The study journal (run_journal.h); "" = none. `study` is what its header
  // must match (scenario, overrides, seed, mode: the CLI builds it). With
  // `resume`, the runs it holds are reused, not recomputed.
  std::string journal_path;
  nlohmann::json study;
  bool resume = false;
  // When set and true (a signal handler sets it), no new run starts; runs in
  // flight finish and are journaled, and the result says it was interrupted.
  const std::atomic<bool>* stop = nullptr;
  // The joint methods' solver settings (evaluation.h); the CLI keeps the
  // defaults. Not part of `study`: a caller that changes them must not
  // resume a journal written with others.
  JointMethodOptions joint_methods;
  // Other processes to share the runs with (run_distributor.h; the MPI ranks
  // of a distributed study), or null: this process alone. Not part of
  // `study`: the results are the same bytes either way. `task` names this
  // Monte Carlo to them (a study's point index).
  RunDistributor* distributor = nullptr;
  int task = 0;
  std::string Check() const;  // empty when valid; names the fields, not CLI flags
};

inline constexpr int kMaxMonteCarloRuns = 1000000;

struct MethodStats {
  std::string name;                  // "usual", "paper", ...
  bool calibrates = false;           // has h and delta psi (Tables IV-V)
  ErrorStats north_m, east_m, up_m;  // target error, metres
  ErrorStats h_m;                    // h hat - h, metres (calibrating methods)
  ErrorStats yaw_bias_deg;           // delta psi hat - delta psi, degrees (calibrating methods)
  int succeeded = 0;
  // Of `succeeded`: runs whose estimate came from a solve stopped at its
  // iteration cap (MethodResult::capped; the joint methods only).
  int capped = 0;
  std::map<std::string, int> failures;  // reason -> count
  // NEES of the method's own covariance over its successful runs (dof 0:
  // the method reports no covariance).
  estimator::NeesSummary nees;
};

// The Cramer-Rao lower bound at the scenario's truth (cramer_rao.h): the
// true poses of the frames that see the GOI (and the target) as nuisance
// parameters under the scenario's noise model.
struct CramerRaoFigures {
  bool ok = false;
  std::string message;              // why not, when !ok
  double yaw_bias_sigma_deg = 0.0;  // bound on delta psi
  double h_sigma_m = 0.0;           // bound on h
  Eigen::Vector3d goi_sigma_ned_m = Eigen::Vector3d::Zero();
  // Bound on the target from every frame that sees it (fused), with the
  // target on the GOI's plane; NED sigma, metres.
  Eigen::Vector3d target_sigma_ned_m = Eigen::Vector3d::Zero();
};

// One secondary target's shot over the runs (MonteCarloResult::targets).
struct TargetStudyStats {
  std::string name;
  std::vector<MethodStats> methods;  // as MonteCarloResult::methods, at its own shot frame
};

struct MonteCarloResult {
  std::string scenario_name;
  scenes::Maneuver maneuver = scenes::Maneuver::kOverflight;
  MonteCarloOptions options;
  std::vector<MethodStats> methods;  // in the runs' method order
  // scenario.other_targets' secondary targets, in order (empty without).
  std::vector<TargetStudyStats> targets;
  CramerRaoFigures crlb;
  double mean_goi_bearings = 0.0;
  double mean_target_bearings = 0.0;
  // Table III: the fixed-point trace of the first run the paper's method solved.
  std::uint64_t trace_run = 0;
  std::vector<double> yaw_bias_trace_deg;
  std::vector<double> h_trace_m;
  double seconds = 0.0;      // wall time of the runs
  DetectionStats detection;  // rendered mode: over every run and frame
  // Rendered mode: the pixels traced (RenderedStudyRegion), kFull or kTags.
  scenes::RenderRegion render_region = scenes::RenderRegion::kFull;
  std::vector<RunResult> runs;  // every run that gave a result, in run order

  // Runs that threw instead of giving a result, counted by cause
  // ("bad_input", "out_of_memory", "internal_error"), and the first few
  // messages, each naming the run index and seed.
  std::map<std::string, int> run_failures;
  std::vector<std::string> run_failure_messages;

  // Stopped by options.stop before every run had finished: the figures above
  // are not computed; the finished runs are in the journal.
  bool interrupted = false;
  int runs_finished = 0;    // runs with a result or a failure (this call and the journal)
  int runs_computed = 0;    // run by this call
  int runs_resumed = 0;     // read back from the journal
  int journal_dropped = 0;  // journal records that failed their check (recomputed)

  const MethodStats* Find(const std::string& name) const;
};

// The region a rendered study traces: render.region when the scenario sets
// it, else kTags with the Embree backend (the detections are those of full
// frames, docs/renderer.md "Tag windows") and kFull with OSMesa, which draws
// whole frames only.
scenes::RenderRegion RenderedStudyRegion(const scenes::Scenario& scenario);

// Throws scenes::InputError when options.Check() fails (before any run or
// journal is touched), and OutputError /
// OutputPathError (atomic_file.h) when the journal cannot be used. A run that
// throws is counted in run_failures, never ends the study.
MonteCarloResult RunMonteCarlo(const scenes::Scenario& scenario, const MonteCarloOptions& options);

// The JSON report: a block per method ("usual", "paper", ...) with north_m,
// east_m and, for calibrating methods, up_m, h_m, yaw_bias_deg, each with rms,
// std, max, mean, count; its successes, capped solves and failures by
// reason; the eq (16) trace.
nlohmann::json ToJson(const MonteCarloResult& result, const scenes::Scenario& scenario);

// One line per run: run, bearings, outcome and every error (CSV with a header).
std::string RunsCsv(const MonteCarloResult& result);

}  // namespace geoloc::harness
