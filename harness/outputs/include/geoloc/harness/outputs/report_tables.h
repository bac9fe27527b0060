#pragma once
// The tables report.html shows (html_report.h's Table), shared by the run's
// and the study's reports: one row per method of a run, and the detector's
// figures.
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/evaluation.h"

namespace geoloc::harness {

// Per method: outcome, delta psi hat, h hat, and the target's north, east,
// up and horizontal error (or, with no target truth, its NED estimate).
std::vector<std::string> MethodTableHeader(const TruthKnown& known);
std::vector<std::vector<std::string>> MethodTableRows(const RunResult& result,
                                                      const TruthKnown& known);

// Frames, sightings in view and detected per object, the detection rate,
// the error rms and max against the analytic centre, and the misses by cause.
std::vector<std::string> DetectionTableHeader();
std::vector<std::string> DetectionTableRow(const std::string& label, const DetectionStats& d);

// `v` with `digits` decimals.
std::string FixedText(double v, int digits);

}  // namespace geoloc::harness
