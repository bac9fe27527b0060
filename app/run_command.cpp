#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "geoloc/harness/evaluation.h"
#include "geoloc/harness/run_outputs.h"
#include "geoloc/harness/synthetic_source.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::app {
namespace {

struct RunArgs {
  std::string scenario_path, out_dir, mode = "synthetic";
  std::vector<std::string> sets;
  std::uint64_t seed = 1;
};

int Run(const RunArgs& a) {
  const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.sets);
  harness::SyntheticObservationSource source(scenario, a.seed, 0);
  const harness::Observations obs = harness::CollectObservations(scenario, source);
  const harness::RunResult result = harness::EstimateAndScore(scenario, obs, 0);

  std::cout << "geoloc run: " << scenario.name << " (" << a.mode << "), " << obs.frames_flown
            << " frames, GOI seen in " << result.goi_bearings << ", target in "
            << result.target_bearings << "\n";
  bool any_ok = false;
  for (const harness::MethodResult& m : result.methods) {
    if (!m.ok) {
      std::cout << "  " << m.name << ": FAILED (" << m.reason << "): " << m.message << "\n";
      continue;
    }
    any_ok = any_ok || m.calibrates;
    std::cout << "  " << m.name << ":";
    if (m.calibrates) {
      std::cout << " yaw bias " << m.yaw_bias_deg << " deg (error " << m.yaw_bias_error_deg
                << "), h " << m.h_m << " m (error " << m.h_error_m << "),";
    }
    std::cout << " target error north " << m.target_error_ned_m.x() << " m, east "
              << m.target_error_ned_m.y() << " m, up " << 0.0 - m.target_error_ned_m.z() << " m\n";
  }
  if (!any_ok) {
    std::cerr << "geoloc run: no method calibrated and located the target; nothing written to "
              << a.out_dir << "\n";
    return 3;
  }
  harness::WriteRunOutputs(a.out_dir, harness::FormatRunOutputs(scenario, obs, result, a.mode));
  std::cout << "wrote " << a.out_dir
            << "/{detections.csv,measurements.csv,estimate.json,report.md}\n";
  return 0;
}

}  // namespace

CommandRunner AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "One flight: observe, calibrate, locate the target, score; write the outputs");
  cmd->add_option("scenario", args->scenario_path, "Scenario YAML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--mode", args->mode, "Frame source")
      ->check(CLI::IsMember({"synthetic"}))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the sensor noise")->capture_default_str();
  cmd->add_option("--set", args->sets, "Override a scenario field: path.to.key=value")->take_all();
  return [cmd, args]() { return cmd->parsed() ? Run(*args) : -1; };
}

}  // namespace geoloc::app
