// `geoloc estimate`: a recorded (or exported) flight dataset end to end
// (docs/dataset-format.md, harness/pipeline/recorded_flight.h): the
// calibration and geolocation stages of `geoloc run` on its frames, with
// run's outputs. This file holds the flags.
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "flight_exit.h"
#include "geoloc/harness/pipeline/recorded_flight.h"
#include "geoloc/version.h"
#include "imaging_commands.h"
#include "progress.h"

namespace geoloc::app {
namespace {

int Estimate(harness::RecordedFlightOptions& o) {
  std::unique_ptr<Progress> progress;
  o.progress = [&progress](int done, int total) {
    if (!progress) progress = std::make_unique<Progress>(total, "frames");
    progress->Update(done);
  };
  return FlightExitCode(harness::RunRecordedFlight(o, {kVersion, kSourceRevision, CommandLine()}));
}

}  // namespace

CommandRunner AddEstimateCommand(CLI::App& app) {
  auto args = std::make_shared<harness::RecordedFlightOptions>();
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
