// `geoloc run`: one flight end to end. Frames are rendered and detected
// (rendered mode, for scenarios with a world) or projected analytically
// (synthetic mode); then every estimator calibrates and locates the target
// (harness/pipeline/scenario_flight.h). This file holds the flags.
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "flight_exit.h"
#include "geoloc/harness/pipeline/scenario_flight.h"
#include "geoloc/version.h"
#include "imaging_commands.h"
#include "progress.h"

namespace geoloc::app {
namespace {

struct RunArgs {
  harness::ScenarioFlightOptions flight;
  std::string mode = "auto", export_log = "ned";  // --mode, --export-log
  ScenarioOverrides overrides;
};

int Run(RunArgs& a) {
  a.flight.mode = *harness::SourceModeFromName(a.mode);  // CLI11 checked the name
  a.flight.export_position = a.export_log == "wgs84" ? harness::NavPositionColumns::kWgs84
                                                     : harness::NavPositionColumns::kNorthEastDown;
  a.flight.overrides = a.overrides.All();
  std::unique_ptr<Progress> progress;
  a.flight.progress = [&progress](int done, int total) {
    if (!progress) progress = std::make_unique<Progress>(total, "frames");
    progress->Update(done);
  };
  return FlightExitCode(
      harness::RunScenarioFlight(a.flight, {kVersion, kSourceRevision, CommandLine()}));
}

}  // namespace

CommandRunner AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(kRunCommand.name, kRunCommand.description);
  cmd->add_option("scenario", args->flight.scenario_path, "Scenario YAML file")->required();
  cmd->add_option("--out", args->flight.out_dir, "Output directory")->required();
  cmd->add_option("--mode", args->mode,
                  "Frame source: rendered (render + AprilTag), synthetic (analytic), or auto "
                  "(rendered when the scenario has a world)")
      ->check(CLI::IsMember(
          harness::SourceModeNames({harness::SourceMode::kAuto, harness::SourceMode::kRendered,
                                    harness::SourceMode::kSynthetic})))
      ->capture_default_str();
  cmd->add_option("--seed", args->flight.seed, "Seed of the sensor noise")
      ->check(NonNegativeInteger())
      ->capture_default_str();
  cmd->add_option("--threads", args->flight.threads, "Render threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_flag("--save-frames", args->flight.save_frames, "Also write the rendered frames as PNG");
  cmd->add_option("--export-dataset", args->flight.export_dir,
                  "Also write the flight as a dataset (rendered frames, the navigation log the "
                  "estimator saw, camera, mount, truth) for geoloc estimate; "
                  "docs/dataset-format.md");
  cmd->add_option("--export-log", args->export_log,
                  "The exported log's columns: ned (north/east/down metres, radians: exact) or "
                  "wgs84 (latitude/longitude/ellipsoidal height, degrees)")
      ->check(CLI::IsMember({"ned", "wgs84"}))
      ->capture_default_str();
  cmd->add_option("--expect", args->flight.expectations,
                  "A bound on the result, 'METHOD.FIELD OP NUMBER' (OP: < <= > >= ==), e.g. "
                  "'joint_fused.horizontal_error_m < 6'; repeatable; exit 6 when one fails. "
                  "Fields: horizontal_error_m, vertical_error_m, error_north_m, error_east_m, "
                  "error_up_m, yaw_bias_error_deg, abs_yaw_bias_error_deg, h_error_m, "
                  "abs_h_error_m, ok (1/0); docs/outputs.md")
      ->expected(1)
      ->allow_extra_args(false)  // one expression per --expect: it never swallows the scenario
      ->take_all();
  cmd->add_option("--junit", args->flight.junit_path,
                  "Write the --expect results as a JUnit XML report to this file");
  args->overrides.AddTo(cmd);
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
