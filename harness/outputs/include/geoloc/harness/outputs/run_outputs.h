#pragma once
// The outputs of `geoloc run`: detections.csv, measurements.csv,
// estimate.json, report.md and report.html. The command writes them into a staging
// directory (atomic_file.h, StagedDirectory) that replaces --out as one unit.
// A run whose estimation failed still writes the detections, the
// measurements and a report marked FAILED saying why, but no estimate.json,
// so nothing that reads estimates mistakes it for a result.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct RunOutputs {
  std::string detections_csv;    // one line per frame and object: truth vs detected pixel
  std::string measurements_csv;  // one line per frame: measured nav and the pixels used
  // One line per target, frame that detects it and single-frame method: the
  // estimate and its error against the target's position at that frame
  // (RunResult::targets; a decoy has none). Empty when result.targets is.
  std::string targets_csv;
  std::string estimate_json;  // per method: delta psi, h, target (NED and WGS84), errors;
                              // empty for a failed run
  std::string report_md;      // summary table for people
  // report.html (run_report_html.h): the caller fills it (it needs the
  // rendered frames); empty = not written.
  std::string report_html;
};

// What produced a run, so a reader of estimate.json can reproduce it: the
// program's version and source revision (the app knows them; the harness
// does not) and the seed of the sensor noise.
struct RunProvenance {
  std::string version = "unknown";          // geoloc's project version
  std::string source_revision = "unknown";  // `git describe --always --dirty` at configure time
  std::uint64_t seed = 0;                   // --seed
};

// `failure`: "" for a run that located the target; else why not, and the
// outputs are those of a failed run. `extra_estimate_json`: an object whose
// keys join estimate.json's top level (geoloc estimate's "dataset" block).
RunOutputs FormatRunOutputs(const scenes::Scenario& scenario, const Observations& observations,
                            const RunResult& result, const std::string& mode,
                            const std::string& failure = "", const RunProvenance& provenance = {},
                            const nlohmann::json& extra_estimate_json = nlohmann::json::object());

// Writes the files into the existing directory `dir` (the staging directory
// of the run). Throws OutputError naming the file on I/O errors.
void WriteRunOutputs(const std::string& dir, const RunOutputs& outputs);

}  // namespace geoloc::harness
