#pragma once
// Accuracy studies: one Monte Carlo (monte_carlo.h) per point of a study,
// each point the scenario with its own overrides. Every point draws the same
// run seeds (run i of every point draws its noise from (seed, i): common
// random numbers), so curves are smooth and points compare pair by pair.
// `geoloc sweep` makes the points a grid of --vary axes; `geoloc budget`
// (budget.h) one point per noise source.
//
// A study with a journal directory survives an interrupt: a finished point
// is kept there as its record and never run again; the runs of the point in
// flight are in its Monte Carlo journal (run_journal.h), so a resumed study
// computes only what is missing and its outputs are byte-identical to an
// uninterrupted one's.
#include <atomic>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geoloc/harness/montecarlo/monte_carlo.h"

namespace geoloc::harness {

// One --vary: its keys (several joined by '+' take the same value at every
// point) and the values, in sweep order.
struct SweepAxis {
  std::vector<std::string> keys;    // dotted scenario paths, list items as world.tags[1].size_m
  std::vector<std::string> values;  // YAML values as text
  std::string Name() const;         // the keys joined by '+'
};

inline constexpr int kMaxStudyPoints = 10000;

// "KEY=V1,V2,..." (commas inside [...], {...} or quotes do not split) or
// "KEY=START:STOP:STEP" (numbers; STOP is included when it is a whole number
// of steps from START, within 1e-9 of a step); "K1+K2=..." links keys.
// Throws scenes::InputError naming the --vary and what would fix it.
SweepAxis ParseVary(const std::string& text);

struct StudyPoint {
  std::string label;                         // budget: the noise source ("baro"); sweep: ""
  std::vector<std::string> values;           // sweep: the value of each axis
  std::vector<std::string> overrides;        // "key=value", applied after the study's --set
  SourceMode mode = SourceMode::kSynthetic;  // kSynthetic or kRendered
};

// The grid of `axes` (the first axis slowest, the last fastest), every point
// in `mode`. Throws scenes::InputError for no axis, a key in two axes or
// more than kMaxStudyPoints points.
std::vector<StudyPoint> GridPoints(const std::vector<SweepAxis>& axes, SourceMode mode);

struct StudyProgress {
  int points = 0;
  int points_done = 0;
  long long runs = 0;           // runs of every point
  long long runs_done = 0;      // finished, this call's and the journal's
  long long runs_computed = 0;  // run by this call
  double seconds = 0.0;         // since the call began
};

struct StudyOptions {
  std::string command = "sweep";  // "sweep" or "budget": names the study in its journal
  int runs = 100;                 // Monte Carlo runs of every point
  std::uint64_t seed = 1;         // run i of every point draws from (seed, i)
  int threads = 0;                // worker threads of each Monte Carlo; 0 = all cores
  // Where finished points and the Monte Carlo journal of the point in flight
  // are kept; "" = nowhere (an interrupt loses the study). Made if missing;
  // if it is there, `resume` must be set and it must hold this study.
  std::string journal_dir;
  bool resume = false;
  // Keep every run's errors in the point's record ("run_errors": per method
  // the run indices and each run's north, east, up, h and delta psi error,
  // null where the method failed), for statistics that pair points run by
  // run (the budget's). Not written to StudyJson's points.
  bool keep_run_errors = false;
  // The joint methods' solver settings of every point's Monte Carlo
  // (MonteCarloOptions::joint_methods); the CLI keeps the defaults. Like
  // there, not part of the journal's key: do not resume a study with others.
  JointMethodOptions joint_methods;
  // When set and true (a signal handler sets it), no new run starts; the
  // runs in flight finish and are journaled, and the result is interrupted.
  const std::atomic<bool>* stop = nullptr;
  // Other processes to share every point's runs with (run_distributor.h),
  // or null; point i is their task i. The outputs are the same bytes.
  RunDistributor* distributor = nullptr;
  // Called after each run and point (from worker threads: the callee
  // serialises).
  std::function<void(const StudyProgress&)> on_progress;
  std::string Check() const;  // empty when valid
};

struct PointResult {
  // The point's figures: the same for any thread count and after a resume
  // (StudyJson documents the keys; docs/outputs.md).
  nlohmann::json record;
  bool reused = false;    // read back from the journal directory, not run
  double seconds = 0.0;   // wall time this call spent on it
  int runs_computed = 0;  // runs this call computed for it
  int runs_resumed = 0;   // runs read back from its Monte Carlo journal
};

struct StudyResult {
  std::string command;                 // options.command
  std::string scenario_path;           // as given
  std::string scenario_text;           // the file as read
  std::vector<std::string> overrides;  // the study's --set, before each point's
  std::vector<SweepAxis> axes;         // sweep: the --vary axes; budget: none
  StudyOptions options;
  std::vector<StudyPoint> points;
  std::vector<PointResult> results;  // the finished points, in order (all unless interrupted)
  bool interrupted = false;          // stopped by options.stop before the last point finished
  double seconds = 0.0;              // wall time of this call
  long long runs_computed = 0;       // over the points, this call
  long long runs_resumed = 0;        // read back from Monte Carlo journals
  int points_reused = 0;             // finished points read back from the journal directory
  int journal_dropped = 0;           // damaged records dropped (and recomputed)
};

// The Monte Carlo options of a point (no journal, progress or stop): its
// mode and the study's runs, seed, threads and solver settings. RunStudy
// runs each point with these, and so does every process it shares runs with.
MonteCarloOptions StudyPointOptions(const StudyOptions& options, const StudyPoint& point);

// Loads and checks every point's scenario, as RunStudy does before its first
// run: throws scenes::InputError naming the point and its overrides (and for
// a --set of a key that an axis sweeps).
std::vector<scenes::Scenario> LoadStudyPoints(const std::string& scenario_path,
                                              const std::vector<std::string>& overrides,
                                              const std::vector<SweepAxis>& axes,
                                              const std::vector<StudyPoint>& points);

// Loads and checks every point's scenario before any run (an error names the
// point and its overrides: scenes::InputError), claims the journal directory
// (OutputPathError when it holds another study, or is there without
// `resume`), then runs the points in order.
StudyResult RunStudy(const std::string& scenario_path, const std::vector<std::string>& overrides,
                     const std::vector<SweepAxis>& axes, const std::vector<StudyPoint>& points,
                     const StudyOptions& options);

// Removes a finished study's journal directory: its study.json and point
// files; a directory that holds anything else is left as it is.
void RemoveStudyJournal(const std::string& dir);

// Who made the outputs (geoloc --version's figures) and how it was called.
struct StudyProvenance {
  std::string version;
  std::string source_revision;
  std::string command_line;
};

// The study's JSON: provenance, the scenario (its text, the overrides and
// the resolved text), the seeds, every point's record, and `execution`, the
// only part that depends on the machine, the thread count or a resume.
nlohmann::json StudyJson(const StudyResult& result, const StudyProvenance& provenance);

// The tidy CSV: one row per point x method x quantity (and x detector figure
// for rendered points), the varied keys as columns.
std::string StudyCsv(const StudyResult& result);

// A text table for people: per point and method the rms of the target's
// horizontal and up error, of delta psi and h, with the CRLB.
std::string StudyTable(const StudyResult& result);

// The quantities of a method in a record, in report order, and their units.
const std::vector<std::pair<std::string, std::string>>& StudyQuantities();

// A JSON value as a CSV field: integers as such, doubles to 10 significant
// digits, null as an empty field, text quoted when it must be (RFC 4180).
std::string CsvField(const nlohmann::json& value);

}  // namespace geoloc::harness
