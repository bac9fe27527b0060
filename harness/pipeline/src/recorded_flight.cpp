#include "geoloc/harness/pipeline/recorded_flight.h"

#include <cmath>
#include <iostream>
#include <string>

#include "geoloc/harness/imaging/recorded_source.h"
#include "geoloc/scenes/dataset_manifest.h"
#include "geoloc/scenes/enum_names.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {
namespace {

// Why no frame showed the GOI, in the dataset's words.
std::string NoGoiMessage(const Dataset& d) {
  const scenes::DatasetTag& goi = d.manifest.tags[d.manifest.goi_tag];
  return d.manifest.path + ": no frame shows the GOI: its tag (" + goi.family + " id " +
         std::to_string(goi.id) + ", " + goi.where + ") was detected in none of the " +
         std::to_string(d.frames.size()) + " frames of " + d.frames_path +
         "; check the tag's family and id, the detector: settings, and that the frames show it";
}

// The time-offset check of a flight: run when asked and the GOI has the
// bearings the search needs.
struct OffsetCheck {
  bool checked = false;
  TimeOffsetFit fit;
};

// The header lines: the dataset, its navigation, the time-offset check.
void PrintEstimateSummary(const RecordedFlightOptions& o, const Dataset& d,
                          const scenes::Scenario& view, const RecordedObservationSource& source,
                          const Observations& obs, const RunResult& result, double seconds,
                          OffsetCheck& check) {
  std::cout << "geoloc estimate: " << view.name << " (" << d.maneuver_source << ": "
            << scenes::ManeuverName(d.maneuver) << "), " << obs.frames_flown << " frames in "
            << seconds << " s, GOI seen in " << result.goi_bearings << ", target in "
            << result.target_bearings << "\n"
            << "  navigation: " << d.nav_rate_hz << " Hz (" << d.nav_rate_source << "), "
            << d.speed_mps << " m/s (" << d.speed_source << ")"
            << (o.time_offset_s != 0.0 ? ", --time-offset " + std::to_string(o.time_offset_s) + " s"
                                       : std::string())
            << "\n";
  check.checked = o.check_time_offset && result.goi_bearings >= 3;
  if (!check.checked) return;
  check.fit = FitTimeOffset(view, obs, source.navigation(), o.time_offset_s);
  if (check.fit.suggests_offset) {
    std::cerr << "geoloc estimate: warning: " << check.fit.message << "\n";
  } else {
    std::cout << "  time offset check: " << check.fit.message << "\n";
  }
}

}  // namespace

std::string RecordedFlightOptions::Check() const {
  if (dataset.empty()) return "the dataset is not given";
  if (out_dir.empty()) return "--out is not given";
  if (!std::isfinite(time_offset_s) || std::abs(time_offset_s) > 3600.0) {
    return "--time-offset must be within [-3600, 3600] s (got " + std::to_string(time_offset_s) +
           ")";
  }
  return "";
}

nlohmann::json DatasetBlock(const Dataset& d, const TimeOffsetFit& fit, bool checked) {
  nlohmann::json j;
  j["manifest"] = d.manifest.path;
  j["frames_file"] = d.frames_path;
  j["navigation_file"] = d.navigation.path;
  j["calibration_file"] = d.calibration_path;
  j["calibration_format"] = scenes::CalibrationFormatName(d.camera.format);
  j["maneuver"] = scenes::ManeuverName(d.maneuver);
  j["maneuver_source"] = d.maneuver_source;
  j["navigation_rate_hz"] = d.nav_rate_hz;
  j["navigation_rate_source"] = d.nav_rate_source;
  j["speed_mps"] = d.speed_mps;
  j["speed_source"] = d.speed_source;
  j["origin_source"] = d.origin_source;
  j["first_record_time_s"] = d.navigation.first_record_time_s;
  j["time_offset_s"] = d.time_offset_s;
  if (checked) {
    nlohmann::json c;
    c["searched"] = fit.searched;
    c["message"] = fit.message;
    if (fit.searched) {
      c["best_offset_s"] = fit.best_offset_s;
      c["searched_s"] = {fit.searched_from_s, fit.searched_to_s};
      c["residual_at_given"] = fit.residual_at_given;
      c["residual_at_best"] = fit.residual_at_best;
      c["bearings"] = fit.bearings;
      c["residual"] = fit.against_truth ? "truth_goi_mean_reprojection" : "fitted_goi_reprojection";
      c["suggests_offset"] = fit.suggests_offset;
    }
    j["time_offset_check"] = c;
  }
  return j;
}

FlightResult RunRecordedFlight(const RecordedFlightOptions& o, const ProgramInfo& program) {
  if (const std::string problem = o.Check(); !problem.empty()) throw scenes::InputError(problem);
  FlightJob job;
  job.command = "geoloc estimate";
  job.expectations = ParseExpectations(o.expectations, job.command);
  DatasetReadOptions read;
  read.frames_file = o.frames_file;
  read.navigation_file = o.navigation_file;
  read.calibration_file = o.camera_file;
  read.overrides = o.sets;
  read.time_offset_s = o.time_offset_s;
  const Dataset dataset = ReadDataset(o.dataset, read);
  const scenes::Scenario view = ScenarioView(dataset);
  job.truth_known = TruthKnownOf(dataset);
  CheckExpectationMethods(job.expectations, view.estimator.methods);
  CheckExpectationTruth(job.expectations, *job.truth_known);

  // Outputs claimed before any frame is decoded; none may overwrite an input.
  FlightClaims claims = ClaimFlightOutputs(o.out_dir, o.junit_path, dataset.InputPaths());
  RecordedObservationSource source(dataset, RecordedSourceOptionsFor(dataset));
  job.scenario = &view;
  job.mode = SourceMode::kRecorded;
  job.source = &source;
  job.shot_frame = dataset.shot_frame;
  job.claims = &claims;
  job.out_dir = o.out_dir;
  job.junit_path = o.junit_path;
  job.provenance = {program.version, program.source_revision, 0};
  job.junit_properties = {{"dataset", dataset.manifest.path},
                          {"mode", SourceModeName(job.mode)},
                          {"time_offset_s", std::to_string(o.time_offset_s)},
                          {"version", program.version},
                          {"source_revision", program.source_revision}};
  // The page shows the manifest as the user wrote it (its --set overrides
  // are in estimate.json's provenance).
  job.scenario_text =
      scenes::ReadInputFile(dataset.manifest.path, scenes::kMaxManifestBytes, "dataset manifest");
  job.no_goi_message = NoGoiMessage(dataset);
  job.print_positions = true;
  job.frame_image = [&source]() { return &source.last_image(); };
  job.progress = o.progress;
  OffsetCheck check;
  job.print_summary = [&](const Observations& obs, const RunResult& result, double seconds) {
    PrintEstimateSummary(o, dataset, view, source, obs, result, seconds, check);
  };
  job.extra_estimate_json = [&](const Observations&, const RunResult&) {
    return nlohmann::json{{"dataset", DatasetBlock(dataset, check.fit, check.checked)}};
  };
  return RunFlight(job);
}

}  // namespace geoloc::harness
