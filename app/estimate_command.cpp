// `geoloc estimate`: a recorded (or exported) flight dataset end to end
// (docs/dataset-format.md). The frames are decoded and their AprilTags
// detected, each frame is matched to the navigation log by time, and the
// calibration and geolocation stages of `geoloc run` (the same harness code)
// locate the target; the outputs are `run`'s, scored against the dataset's
// truth when it has one.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "expectations.h"
#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/dataset/time_offset.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/imaging/recorded_source.h"
#include "geoloc/harness/imaging/run_report_html.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/outputs/geo_exports.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/scenes/dataset_manifest.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/version.h"
#include "imaging_commands.h"
#include "progress.h"

namespace geoloc::app {
namespace {

struct EstimateArgs {
  std::string dataset, out_dir, junit_path;
  std::string frames_file, navigation_file, camera_file;  // override the manifest's files
  std::vector<std::string> sets;                          // --set on the manifest
  std::vector<std::string> expectations;                  // --expect, as typed
  double time_offset_s = 0.0;
  bool check_time_offset = true;
};

// What estimate.json says of the dataset beside run's keys: where each
// derived value came from, the time offset and its check.
nlohmann::json DatasetBlock(const harness::Dataset& d, const harness::TimeOffsetFit& fit,
                            bool checked) {
  nlohmann::json j;
  j["manifest"] = d.manifest.path;
  j["frames_file"] = d.frames_path;
  j["navigation_file"] = d.navigation.path;
  j["calibration_file"] = d.calibration_path;
  j["calibration_format"] = scenes::CalibrationFormatName(d.camera.format);
  j["maneuver"] = d.maneuver == scenes::Maneuver::kOverflight ? "overflight" : "loiter";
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

// Why no frame showed the GOI, in the dataset's words.
std::string NoGoiMessage(const harness::Dataset& d) {
  const scenes::DatasetTag& goi = d.manifest.tags[d.manifest.goi_tag];
  return d.manifest.path + ": no frame shows the GOI: its tag (" + goi.family + " id " +
         std::to_string(goi.id) + ", " + goi.where + ") was detected in none of the " +
         std::to_string(d.frames.size()) + " frames of " + d.frames_path +
         "; check the tag's family and id, the detector: settings, and that the frames show it";
}

int Estimate(const EstimateArgs& a) {
  std::vector<Expectation> expectations;
  for (const std::string& text : a.expectations) {
    expectations.push_back(ParseExpectation(text, scenes::EstimatorSpec::AllMethods()));
    if (const std::string note = SignedBoundNote(expectations.back()); !note.empty()) {
      std::cerr << "geoloc estimate: note: " << note << "\n";
    }
  }
  harness::DatasetReadOptions read;
  read.frames_file = a.frames_file;
  read.navigation_file = a.navigation_file;
  read.calibration_file = a.camera_file;
  read.overrides = a.sets;
  read.time_offset_s = a.time_offset_s;
  const harness::Dataset dataset = harness::ReadDataset(a.dataset, read);
  const scenes::Scenario view = harness::ScenarioView(dataset);
  const harness::TruthKnown known = harness::TruthKnownOf(dataset);
  CheckExpectationMethods(expectations, view.estimator.methods);
  CheckExpectationTruth(expectations, known);

  // Outputs claimed before any frame is decoded; none may overwrite an input.
  const std::vector<std::string> inputs = dataset.InputPaths();
  harness::RefuseDirectoryHoldingInputs(a.out_dir, inputs, "--out");
  std::optional<harness::StagedFile> junit;
  if (!a.junit_path.empty()) {
    harness::RefuseOverwritingInputs(a.junit_path, inputs, "--junit");
    if (harness::PathWithin(a.junit_path, a.out_dir)) {
      throw harness::OutputPathError("--junit " + a.junit_path + " is inside --out " + a.out_dir +
                                     ", which is replaced as a whole; write it elsewhere");
    }
    junit.emplace(a.junit_path, "--junit");
  }
  harness::StagedDirectory staged(a.out_dir, "report.md", "--out");

  harness::RecordedObservationSource source(dataset, harness::RecordedSourceOptionsFor(dataset));
  Progress progress(source.frame_count(), "frames");
  // A few frames for report.html, cropped around the tags as they go by.
  harness::FrameSnapshotCollector snapshots;
  const auto start = std::chrono::steady_clock::now();
  harness::Observations obs = harness::CollectObservations(
      view.camera.intrinsics, dataset.shot_frame, source, [&](const harness::FrameObservation& f) {
        snapshots.Offer(f, source.last_image());
        progress.Update(f.frame_index + 1);
      });
  obs.truth_known = known;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  harness::RunResult result = harness::EstimateAndScore(view, obs, 0);
  harness::ScoreTargets(view, obs, result);

  std::cout << "geoloc estimate: " << view.name << " (" << dataset.maneuver_source << ": "
            << (dataset.maneuver == scenes::Maneuver::kOverflight ? "overflight" : "loiter")
            << "), " << obs.frames_flown << " frames in " << seconds << " s, GOI seen in "
            << result.goi_bearings << ", target in " << result.target_bearings << "\n"
            << "  navigation: " << dataset.nav_rate_hz << " Hz (" << dataset.nav_rate_source
            << "), " << dataset.speed_mps << " m/s (" << dataset.speed_source << ")"
            << (a.time_offset_s != 0.0 ? ", --time-offset " + std::to_string(a.time_offset_s) + " s"
                                       : std::string())
            << "\n";
  harness::TimeOffsetFit fit;
  if (a.check_time_offset && result.goi_bearings >= 3) {
    fit = harness::FitTimeOffset(view, obs, source.navigation(), a.time_offset_s);
    if (fit.suggests_offset) {
      std::cerr << "geoloc estimate: warning: " << fit.message << "\n";
    } else {
      std::cout << "  time offset check: " << fit.message << "\n";
    }
  }
  bool any_ok = false;
  for (const harness::MethodResult& m : result.methods) {
    if (!m.ok) {
      std::cout << "  " << m.name << ": FAILED (" << m.reason << "): " << m.message << "\n";
      continue;
    }
    any_ok = any_ok || m.calibrates;
    std::printf("  %-12s", m.name.c_str());
    if (m.calibrates) std::printf(" yaw bias %7.2f deg, h %7.2f m,", m.yaw_bias_deg, m.h_m);
    const Eigen::Vector3d& p = m.target_in_nav;
    std::printf(" target N %8.2f E %8.2f D %7.2f m", p.x(), p.y(), p.z());
    if (known.points) {
      std::printf(" (err N %6.2f E %6.2f U %5.2f)", m.target_error_ned_m.x(),
                  m.target_error_ned_m.y(), 0.0 - m.target_error_ned_m.z());
    }
    std::printf("\n");
  }
  std::string failure;
  if (!any_ok) {
    failure = result.goi_bearings == 0 ? NoGoiMessage(dataset)
                                       : "no method calibrated and located the target";
    for (const harness::MethodResult& m : result.methods) {
      if (!m.ok && result.goi_bearings > 0) {
        failure += "; " + m.name + ": " + m.message;
        break;
      }
    }
  }
  std::vector<ExpectationOutcome> outcomes;
  bool expectations_met = true;
  for (const Expectation& x : expectations) {
    outcomes.push_back(EvaluateExpectation(x, result));
    std::cout << "  expect " << FormatOutcome(outcomes.back()) << "\n";
    expectations_met = expectations_met && outcomes.back().passed;
  }
  const harness::RunProvenance provenance{kVersion, kSourceRevision, 0};
  harness::RunOutputs outputs =
      harness::FormatRunOutputs(view, obs, result, "recorded", failure, provenance);
  if (!outputs.estimate_json.empty()) {
    nlohmann::json j = nlohmann::json::parse(outputs.estimate_json);
    j["dataset"] = DatasetBlock(dataset, fit, a.check_time_offset && result.goi_bearings >= 3);
    outputs.estimate_json = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  }
  // The page shows the manifest as the user wrote it (its --set overrides
  // are in estimate.json's provenance).
  outputs.report_html = harness::RunReportHtml(
      view, obs, result, "recorded", failure, provenance,
      scenes::ReadInputFile(dataset.manifest.path, scenes::kMaxManifestBytes, "dataset manifest"),
      snapshots.Pick());
  harness::WriteRunOutputs(staged.staging(), outputs);
  if (any_ok) {
    harness::WriteGeoExports(staged.staging(),
                             harness::FormatGeoExports(view, obs, result, provenance));
  }
  staged.Publish();
  if (junit) {
    junit->Commit(JUnitReport(outcomes,
                              {{"dataset", dataset.manifest.path},
                               {"mode", "recorded"},
                               {"time_offset_s", std::to_string(a.time_offset_s)},
                               {"version", kVersion},
                               {"source_revision", kSourceRevision}},
                              "geoloc estimate"));
  }
  if (!any_ok) {
    std::cerr
        << "geoloc estimate: " << failure << "\nwrote " << a.out_dir
        << "/{detections.csv,measurements.csv,targets.csv,report.md,report.html} marked FAILED (no "
           "estimate.json)\n";
    return kExitEstimation;
  }
  std::cout << "wrote " << a.out_dir
            << "/{detections.csv,measurements.csv,targets.csv,estimate.json,estimate.geojson,"
               "estimate.kml,"
               "target.cot.xml,report.md,report.html}"
            << (junit ? " and " + a.junit_path : "") << "\n";
  if (!expectations_met) {
    std::cerr << "geoloc estimate: an expectation failed (see above)\n";
    return kExitExpectation;
  }
  return kExitOk;
}

}  // namespace

CommandRunner AddEstimateCommand(CLI::App& app) {
  auto args = std::make_shared<EstimateArgs>();
  CLI::App* cmd = app.add_subcommand(kEstimateCommand.name, kEstimateCommand.description);
  cmd->add_option("dataset", args->dataset,
                  "Dataset directory (holding dataset.yaml) or the manifest file")
      ->required();
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--frames", args->frames_file, "Frame list to use instead of the manifest's");
  cmd->add_option("--navigation", args->navigation_file,
                  "Navigation log to use instead of the manifest's");
  cmd->add_option("--camera", args->camera_file,
                  "Camera calibration (ROS camera_info or OpenCV YAML) instead of the manifest's");
  cmd->add_option("--time-offset", args->time_offset_s,
                  "Seconds added to each frame's time to find its navigation record (a camera "
                  "clock 0.25 s late against the log's: -0.25)")
      ->check(CLI::Range(-3600.0, 3600.0))
      ->capture_default_str();
  cmd->add_flag("!--no-time-offset-check", args->check_time_offset,
                "Skip the search for a camera-to-navigation time offset");
  cmd->add_option("--set", args->sets, "Override a manifest field: path.to.key=value")->take_all();
  cmd->add_option("--expect", args->expectations,
                  "A bound on the result, 'METHOD.FIELD OP NUMBER', as for geoloc run; error "
                  "fields need the dataset's truth")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all();
  cmd->add_option("--junit", args->junit_path,
                  "Write the --expect results as a JUnit XML report to this file");
  return [cmd, args]() { return cmd->parsed() ? Estimate(*args) : -1; };
}

}  // namespace geoloc::app
