#pragma once
// One flight end to end, the steps `geoloc run` and `geoloc estimate` share:
// the observations collected from a source the caller made (rendered,
// synthetic or recorded), with the report's frame snapshots; every method
// estimated and scored (EstimateAndScore, ScoreTargets) and printed; the
// success rule; the --expect outcomes; the outputs written into the claimed
// staging directory (estimate.json and the map exports only on success) and
// published; the JUnit report committed. The commands' own steps
// (scenario_flight.h, recorded_flight.h) fill a FlightJob and call RunFlight.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/harness/pipeline/expectations.h"
#include "geoloc/harness/sources/observation.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

// How a flight ended. The command line maps it to its exit codes
// (app/exit_codes.h: 0, 3, 6); an estimation failure wins over a failed
// expectation, being the more basic one.
enum class FlightStatus { kOk, kEstimationFailed, kExpectationFailed };

struct FlightResult {
  FlightStatus status = FlightStatus::kOk;
  std::string message;  // why it failed, as printed; "" when ok
};

// What the program says of itself; the harness does not know it.
struct ProgramInfo {
  std::string version = "unknown";
  std::string source_revision = "unknown";
  std::string command_line;  // as typed, for an exported dataset's note
};

// The outputs a flight claims before it flies: --out's staging directory
// (replaced as one unit when the run publishes) and --junit's file.
struct FlightClaims {
  std::unique_ptr<StagedDirectory> staged;
  std::optional<StagedFile> junit;
};

// Claims --out and --junit (`junit_path` "" = none). Throws OutputPathError
// when either would overwrite one of `inputs`, when --out is a directory
// geoloc did not write, or when --junit lies inside --out.
FlightClaims ClaimFlightOutputs(const std::string& out_dir, const std::string& junit_path,
                                const std::vector<std::string>& inputs);

// --expect as typed, parsed before anything runs (a typo is bad input at
// once: scenes::InputError). A signed bound's note goes to stderr after
// "`command`: note: ".
std::vector<Expectation> ParseExpectations(const std::vector<std::string>& texts,
                                           const std::string& command);

struct FlightJob {
  std::string command = "geoloc run";          // the messages' prefix and the JUnit suite
  const scenes::Scenario* scenario = nullptr;  // what is flown (a dataset's ScenarioView)
  SourceMode mode = SourceMode::kSynthetic;    // resolved; printed in the outputs
  ObservationSource* source = nullptr;         // the caller's; observed frame by frame
  // Recorded flights: the dataset's shot frame and what its truth holds;
  // unset, the scenario's shot frames and all of its truth.
  std::optional<int> shot_frame;
  std::optional<TruthKnown> truth_known;
  std::vector<Expectation> expectations;  // ParseExpectations
  FlightClaims* claims = nullptr;         // ClaimFlightOutputs
  std::string out_dir, junit_path;        // as typed, for the messages
  RunProvenance provenance;
  std::vector<std::pair<std::string, std::string>> junit_properties;
  std::string scenario_text;   // report.html's copy of the input as resolved or written
  std::string no_goi_message;  // the failure when no frame showed the GOI; "" = the usual one
  std::string extra_outputs;   // appended to the "wrote DIR/{...}" list (",frames/")
  // Method lines: the errors against truth with the calibration's (run), or
  // the target's position with its error when the truth has points (estimate).
  bool print_positions = false;
  // Per-frame hooks, called in frame order after each frame is observed:
  // `frame_image` gives the image the frame's sightings were detected in, for
  // report.html's snapshots (unset or null: none); `on_frame` does the
  // command's extras (saving frames, a dataset exporter); `progress` counts.
  std::function<const renderer::ImageU8*()> frame_image;
  std::function<void(const FrameObservation&)> on_frame;
  std::function<void(int done, int total)> progress;
  // After estimation, before the method lines: the command's summary lines.
  std::function<void(const Observations&, const RunResult&, double seconds)> print_summary;
  // Keys added to estimate.json's top level (the dataset block); called
  // after print_summary, on success only. Unset or null json: none.
  std::function<nlohmann::json(const Observations&, const RunResult&)> extra_estimate_json;
  // After --out is published, before the JUnit commit (a dataset export).
  std::function<void()> after_publish;

  std::string Check() const;  // "" when the job can run; else what is missing
};

// Flies `job` and writes its outputs. Throws std::invalid_argument when
// job.Check() fails; OutputError when an output cannot be written.
FlightResult RunFlight(const FlightJob& job);

}  // namespace geoloc::harness
