// `geoloc run`: one flight end to end. Frames are rendered and detected
// (rendered mode, for scenarios with a world) or projected analytically
// (synthetic mode); then every estimator calibrates and locates the target.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "expectations.h"
#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/run_report_html.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/outputs/geo_exports.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/version.h"
#include "imaging_commands.h"
#include "input_paths.h"
#include "progress.h"

namespace geoloc::app {
namespace {

struct RunArgs {
  std::string scenario_path, out_dir, mode = "auto", junit_path;
  std::string export_dir, export_log = "ned";  // --export-dataset, --export-log
  std::vector<std::string> expectations;       // --expect, as typed
  ScenarioOverrides overrides;
  std::uint64_t seed = 1;
  bool save_frames = false;
  int threads = 0;
};

// --expect, parsed before anything else runs: a typo is bad input at once.
std::vector<Expectation> ParseExpectations(const RunArgs& a) {
  std::vector<Expectation> out;
  for (const std::string& text : a.expectations) {
    out.push_back(ParseExpectation(text, scenes::EstimatorSpec::AllMethods()));
    if (const std::string note = SignedBoundNote(out.back()); !note.empty()) {
      std::cerr << "geoloc run: note: " << note << "\n";
    }
  }
  return out;
}

// --junit is claimed with the other outputs, before the flight. It may not
// lie inside --out, which is replaced whole when the run publishes.
std::optional<harness::StagedFile> ClaimJunit(const RunArgs& a,
                                              const std::vector<std::string>& inputs) {
  if (a.junit_path.empty()) return std::nullopt;
  harness::RefuseOverwritingInputs(a.junit_path, inputs, "--junit");
  if (harness::PathWithin(a.junit_path, a.out_dir)) {
    throw harness::OutputPathError("--junit " + a.junit_path + " is inside --out " + a.out_dir +
                                   ", which the run replaces as a whole; write it elsewhere");
  }
  return harness::StagedFile(a.junit_path, "--junit");
}

// What the JUnit report says of the run, to reproduce it.
std::vector<std::pair<std::string, std::string>> JunitProperties(const scenes::Scenario& scenario,
                                                                 const std::string& mode,
                                                                 std::uint64_t seed) {
  return {{"scenario", scenario.name},
          {"source", scenario.source_path},
          {"mode", mode},
          {"seed", std::to_string(seed)},
          {"version", kVersion},
          {"source_revision", kSourceRevision}};
}

// Prints each expectation with its measured value; true when all passed.
bool ReportExpectations(const std::vector<ExpectationOutcome>& outcomes) {
  bool all = true;
  for (const ExpectationOutcome& o : outcomes) {
    std::cout << "  expect " << FormatOutcome(o) << "\n";
    all = all && o.passed;
  }
  return all;
}

int Run(const RunArgs& a) {
  const std::vector<Expectation> expectations = ParseExpectations(a);
  const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
  CheckExpectationMethods(expectations, scenario.estimator.methods);
  const harness::RunProvenance provenance{kVersion, kSourceRevision, a.seed};
  // Everything is written into a staging directory claimed now, before the
  // flight (a bad --out fails at once), and swapped in place of --out as one
  // unit at the end: a kill at any point leaves the old set or the new one.
  namespace fs = std::filesystem;
  const std::vector<std::string> inputs = InputPaths(a.scenario_path, scenario);
  harness::RefuseDirectoryHoldingInputs(a.out_dir, inputs, "--out");
  std::optional<harness::StagedFile> junit = ClaimJunit(a, inputs);
  harness::StagedDirectory staged(a.out_dir, "report.md", "--out");
  const fs::path frames_dir = fs::path(staged.staging()) / "frames";
  const std::string mode =
      a.mode == "auto" ? (scenario.has_world ? "rendered" : "synthetic") : a.mode;
  std::unique_ptr<harness::ObservationSource> source;
  harness::RenderedObservationSource* rendered = nullptr;
  if (mode == "rendered") {
    const harness::RenderedSourceOptions options =
        harness::RenderedSourceOptionsFor(scenario, a.threads);
    auto r = std::make_unique<harness::RenderedObservationSource>(scenario, a.seed, 0, options);
    rendered = r.get();
    source = std::move(r);
  } else {
    source = std::make_unique<harness::SyntheticObservationSource>(scenario, a.seed, 0);
  }

  if (a.save_frames && !rendered) {
    std::cerr << "geoloc run: --save-frames needs the rendered mode\n";
    return kExitBadInput;
  }
  if (a.save_frames) fs::create_directories(frames_dir);
  // --export-dataset: claimed like --out, before the flight.
  std::unique_ptr<harness::StagedDirectory> export_staged;
  std::unique_ptr<harness::DatasetWriter> exporter;
  if (!a.export_dir.empty()) {
    if (!rendered) {
      std::cerr
          << "geoloc run: --export-dataset needs the rendered mode (a dataset holds frames)\n";
      return kExitBadInput;
    }
    if (scenario.target.moves()) {
      std::cerr << "geoloc run: --export-dataset: " << scenario.source_path
                << ": the primary target moves (target.track), and a dataset's truth has one "
                   "target position (docs/dataset-format.md); export a scenario whose target "
                   "is static\n";
      return kExitBadInput;
    }
    harness::RefuseDirectoryHoldingInputs(a.export_dir, inputs, "--export-dataset");
    if (harness::PathWithin(a.export_dir, a.out_dir) ||
        harness::PathWithin(a.out_dir, a.export_dir)) {
      throw harness::OutputPathError("--export-dataset " + a.export_dir + " and --out " +
                                     a.out_dir + " overlap; give two separate directories");
    }
    export_staged = std::make_unique<harness::StagedDirectory>(a.export_dir, "dataset.yaml",
                                                               "--export-dataset");
    harness::DatasetWriterOptions o;
    if (a.export_log == "wgs84") {
      o.position = harness::NavPositionColumns::kWgs84;
      o.attitude_in_degrees = true;
    }
    exporter = std::make_unique<harness::DatasetWriter>(export_staged->staging(), o);
  }
  // A few frames for report.html, cropped around the tags as they go by.
  harness::FrameSnapshotCollector snapshots;
  Progress progress(source->frame_count(), "frames");
  double render_ms = 0, wait_ms = 0, detect_ms = 0;
  const auto start = std::chrono::steady_clock::now();
  const harness::Observations obs =
      harness::CollectObservations(scenario, *source, [&](const harness::FrameObservation& f) {
        if (rendered) {
          render_ms += rendered->last_stats().render_ms;
          wait_ms += rendered->last_stats().wait_ms;
          detect_ms += rendered->last_stats().detect_ms;
          if (a.save_frames) {
            char name[32];
            std::snprintf(name, sizeof name, "frame_%06d.png", f.frame_index);
            renderer::WritePng((frames_dir / name).string(), rendered->last_frame().image);
          }
          if (exporter) {
            exporter->AddFrame(f.frame_index, f.time_s, rendered->last_frame().image,
                               f.gimbal_reported);
          }
          snapshots.Offer(f, rendered->last_frame().image);
        }
        progress.Update(f.frame_index + 1);
      });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  harness::RunResult result = harness::EstimateAndScore(scenario, obs, 0);
  harness::ScoreTargets(scenario, obs, result);
  const harness::DetectionStats det = harness::SummarizeDetections(obs);

  std::cout << "geoloc run: " << scenario.name << " (" << mode << "), " << obs.frames_flown
            << " frames in " << seconds << " s (" << obs.frames_flown / seconds
            << " frames/s), GOI seen in " << result.goi_bearings << ", target in "
            << result.target_bearings << "\n";
  if (rendered) {
    const int n = std::max(1, obs.frames_flown);
    std::printf("  per frame: render %.1f ms (overlapped; waited %.1f ms), detect %.1f ms\n",
                render_ms / n, wait_ms / n, detect_ms / n);
    std::printf("  detection error vs analytic centre: %.3f px rms, %.3f px max over %d axes\n",
                det.error_px.rms, det.error_max_px, det.error_px.count);
    for (const auto& [cause, count] : det.misses) {
      std::printf("  missed: %s x%d\n", cause.c_str(), count);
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
    if (m.calibrates) {
      std::printf(" yaw bias %7.2f deg (err %6.2f), h %7.2f m (err %5.2f),", m.yaw_bias_deg,
                  m.yaw_bias_error_deg, m.h_m, m.h_error_m);
    }
    std::printf(" target err N %6.2f E %6.2f U %5.2f m\n", m.target_error_ned_m.x(),
                m.target_error_ned_m.y(), 0.0 - m.target_error_ned_m.z());
  }
  std::string failure;
  if (!any_ok) {
    failure = "no method calibrated and located the target";
    for (const harness::MethodResult& m : result.methods) {
      if (!m.ok) {
        failure += "; " + m.name + ": " + m.message;
        break;
      }
    }
  }
  std::vector<ExpectationOutcome> outcomes;
  for (const Expectation& x : expectations) outcomes.push_back(EvaluateExpectation(x, result));
  const bool expectations_met = ReportExpectations(outcomes);
  harness::RunOutputs outputs =
      harness::FormatRunOutputs(scenario, obs, result, mode, failure, provenance);
  const std::string scenario_text = scenes::ResolvedScenarioText(
      scenes::ReadInputFile(a.scenario_path, scenes::kMaxScenarioBytes, "scenario file"),
      a.scenario_path, a.overrides.All());
  outputs.report_html = harness::RunReportHtml(scenario, obs, result, mode, failure, provenance,
                                               scenario_text, snapshots.Pick());
  harness::WriteRunOutputs(staged.staging(), outputs);
  // Like estimate.json, the map exports exist only for a run that located
  // the target, so nothing reading them mistakes a failure for a fix.
  if (any_ok) {
    harness::WriteGeoExports(staged.staging(),
                             harness::FormatGeoExports(scenario, obs, result, provenance));
  }
  staged.Publish();
  if (exporter) {
    exporter->Finish(scenario, rendered->navigation(),
                     std::string("exported by geoloc ") + kVersion + " (" + kSourceRevision +
                         "), seed " + std::to_string(a.seed) + ":\n  " + CommandLine());
    export_staged->Publish();
    std::cout << "exported the flight as a dataset to " << a.export_dir << " (geoloc estimate "
              << a.export_dir << " --out DIR)\n";
  }
  if (junit) junit->Commit(JUnitReport(outcomes, JunitProperties(scenario, mode, a.seed)));
  const std::string frames = a.save_frames ? ",frames/" : "";
  if (!any_ok) {
    std::cerr << "geoloc run: " << failure << "\nwrote " << a.out_dir
              << "/{detections.csv,measurements.csv,targets.csv,report.md,report.html" << frames
              << "} marked FAILED (no estimate.json)\n";
    return kExitEstimation;  // before kExitExpectation: the more basic failure
  }
  std::cout << "wrote " << a.out_dir
            << "/{detections.csv,measurements.csv,targets.csv,estimate.json,estimate.geojson,"
               "estimate.kml,"
               "target.cot.xml,report.md,report.html"
            << frames << "}" << (junit ? " and " + a.junit_path : "") << "\n";
  if (!expectations_met) {
    std::cerr << "geoloc run: an expectation failed (see above)\n";
    return kExitExpectation;
  }
  return kExitOk;
}

}  // namespace

CommandRunner AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(kRunCommand.name, kRunCommand.description);
  cmd->add_option("scenario", args->scenario_path, "Scenario YAML file")->required();
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--mode", args->mode,
                  "Frame source: rendered (render + AprilTag), synthetic (analytic), or auto "
                  "(rendered when the scenario has a world)")
      ->check(CLI::IsMember({"auto", "rendered", "synthetic"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the sensor noise")
      ->check(NonNegativeInteger())
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Render threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_flag("--save-frames", args->save_frames, "Also write the rendered frames as PNG");
  cmd->add_option("--export-dataset", args->export_dir,
                  "Also write the flight as a dataset (rendered frames, the navigation log the "
                  "estimator saw, camera, mount, truth) for geoloc estimate; "
                  "docs/dataset-format.md");
  cmd->add_option("--export-log", args->export_log,
                  "The exported log's columns: ned (north/east/down metres, radians: exact) or "
                  "wgs84 (latitude/longitude/ellipsoidal height, degrees)")
      ->check(CLI::IsMember({"ned", "wgs84"}))
      ->capture_default_str();
  cmd->add_option("--expect", args->expectations,
                  "A bound on the result, 'METHOD.FIELD OP NUMBER' (OP: < <= > >= ==), e.g. "
                  "'joint_fused.horizontal_error_m < 6'; repeatable; exit 6 when one fails. "
                  "Fields: horizontal_error_m, vertical_error_m, error_north_m, error_east_m, "
                  "error_up_m, yaw_bias_error_deg, abs_yaw_bias_error_deg, h_error_m, "
                  "abs_h_error_m, ok (1/0); docs/outputs.md")
      ->expected(1)
      ->allow_extra_args(false)  // one expression per --expect: it never swallows the scenario
      ->take_all();
  cmd->add_option("--junit", args->junit_path,
                  "Write the --expect results as a JUnit XML report to this file");
  args->overrides.AddTo(cmd);
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
