#pragma once
// The outputs of `geoloc run`: detections.csv, measurements.csv,
// estimate.json and report.md. They are staged in a hidden directory and
// moved into place only when the run succeeded, so a failed run leaves no
// file that looks complete.
#include <string>

#include "geoloc/harness/evaluation.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct RunOutputs {
  std::string detections_csv;    // one line per frame and object: truth vs detected pixel
  std::string measurements_csv;  // one line per frame: measured nav and the pixels used
  std::string estimate_json;     // per method: delta psi, h, target (NED and WGS84), errors
  std::string report_md;         // summary table for people
};

RunOutputs FormatRunOutputs(const scenes::Scenario& scenario, const Observations& observations,
                            const RunResult& result, const std::string& mode);

// Writes the four files into `out_dir` (created if missing) through a
// staging directory renamed file by file at the end. Throws on I/O errors.
void WriteRunOutputs(const std::string& out_dir, const RunOutputs& outputs);

}  // namespace geoloc::harness
