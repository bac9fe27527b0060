#pragma once
// One study point's figures as JSON (private to geoloc_harness): each
// method's error statistics with the CRLB that applies, the detector's
// statistics of a rendered point, and each run's errors (docs/outputs.md).
#include <nlohmann/json.hpp>

#include "geoloc/harness/montecarlo/monte_carlo.h"

namespace geoloc::harness::study {

nlohmann::json DetectionJson(const DetectionStats& d);
// Every method's figures at one point, from its runs.
nlohmann::json FiguresJson(const MonteCarloResult& r);
// Each run's errors per method (StudyOptions::keep_run_errors).
nlohmann::json RunErrorsJson(const MonteCarloResult& r);

}  // namespace geoloc::harness::study
