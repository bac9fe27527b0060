#pragma once
// The error budget by cause (`geoloc budget`): one Monte Carlo per noise
// source alone, then one with all of them, every point a study point
// (sweep.h: the same run seeds, journal and resume). At every point the
// estimators assume the scenario's whole noise model (estimator.noise_model
// pinned at the scenario's sigmas), so they weigh the data the same way
// whichever source is on; only the simulated noise changes. In the linear
// regime the error is then a sum of one term per source, and the mean
// squares of the single sources add up to that of all together.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct NoiseSource {
  std::string name;  // "gps_horizontal", ...: the point's label
  std::string key;   // the scenario key that turns it on ("sensors.sigma_horizontal_m")
  std::string what;  // for people
};

// Every source, in table order: GPS horizontal, baro, AHRS yaw, pitch and
// roll noise, the yaw bias, and the pixel noise (synthetic) or the detection
// noise of the rendered frames (rendered).
std::vector<NoiseSource> NoiseSources(SourceMode mode);

// The study's points: each source the scenario has (its value is not 0)
// alone, then "all". Synthetic mode: every point synthetic. Rendered mode:
// "detection" (navigation noise and yaw bias off) and "all" are rendered,
// the navigation sources synthetic with no pixel noise (the images would
// add the detection noise to them). `scenario` is the one --set made.
std::vector<StudyPoint> BudgetPoints(const scenes::Scenario& scenario, SourceMode mode);

// The sources the scenario lacks (value 0), which have no point.
std::vector<std::string> AbsentSources(const scenes::Scenario& scenario, SourceMode mode);

// The budget: per method and quantity (horizontal_m, up_m, h_m,
// yaw_bias_deg) each source's mean square error, their sum, all together's
// and the ratio of the two, with the CRLB of the all point.
nlohmann::json BudgetJson(const StudyResult& result, const std::vector<std::string>& absent);

// One row per point x method x quantity, with the mean square and its share
// of the sum of the single sources; rows `sum_of_sources` carry the sum.
std::string BudgetCsv(const StudyResult& result);

// The budget as text tables, one per method.
std::string BudgetTable(const StudyResult& result, const std::vector<std::string>& absent);

}  // namespace geoloc::harness
