#include "geoloc/harness/pipeline/scenario_flight.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>

#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/harness/imaging/source_config.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/renderer/image_io.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/scenario_path.h"

namespace geoloc::harness {
namespace {

namespace fs = std::filesystem;

// The options only a rendered flight can serve, and a dataset's one target
// position; checked before any output is claimed.
void CheckModeServes(const ScenarioFlightOptions& o, const scenes::Scenario& s, SourceMode mode) {
  if (mode == SourceMode::kRendered) {
    if (!o.export_dir.empty() && s.target.moves()) {
      throw scenes::InputError(
          "--export-dataset: " + s.source_path +
          ": the primary target moves (target.track), and a dataset's truth has one target "
          "position (docs/dataset-format.md); export a scenario whose target is static");
    }
    return;
  }
  if (o.save_frames) {
    throw scenes::InputError(
        "--save-frames needs the rendered mode (give --mode rendered and a "
        "scenario with a world: block)");
  }
  if (!o.export_dir.empty()) {
    throw scenes::InputError(
        "--export-dataset needs the rendered mode (a dataset holds frames; give --mode rendered "
        "and a scenario with a world: block)");
  }
}

// --export-dataset: claimed like --out, before the flight.
struct DatasetExport {
  std::unique_ptr<StagedDirectory> staged;
  std::unique_ptr<DatasetWriter> writer;
};

DatasetExport ClaimExport(const ScenarioFlightOptions& o, const std::vector<std::string>& inputs) {
  DatasetExport e;
  if (o.export_dir.empty()) return e;
  RefuseDirectoryHoldingInputs(o.export_dir, inputs, "--export-dataset");
  if (PathWithin(o.export_dir, o.out_dir) || PathWithin(o.out_dir, o.export_dir)) {
    throw OutputPathError("--export-dataset " + o.export_dir + " and --out " + o.out_dir +
                          " overlap; give two separate directories");
  }
  e.staged = std::make_unique<StagedDirectory>(o.export_dir, "dataset.yaml", "--export-dataset");
  DatasetWriterOptions w;
  if (o.export_position == NavPositionColumns::kWgs84) {
    w.position = NavPositionColumns::kWgs84;
    w.attitude_in_degrees = true;
  }
  e.writer = std::make_unique<DatasetWriter>(e.staged->staging(), w);
  return e;
}

// The frame sources' summary: the run's header line, and for rendered
// frames the per-frame times, the detection error and the misses.
struct RenderTimes {
  double render_ms = 0, wait_ms = 0, detect_ms = 0;
};

void PrintRunSummary(const scenes::Scenario& s, SourceMode mode, const Observations& obs,
                     const RunResult& result, double seconds, const RenderTimes* times) {
  std::cout << "geoloc run: " << s.name << " (" << SourceModeName(mode) << "), " << obs.frames_flown
            << " frames in " << seconds << " s (" << obs.frames_flown / seconds
            << " frames/s), GOI seen in " << result.goi_bearings << ", target in "
            << result.target_bearings << "\n";
  if (!times) return;
  const DetectionStats det = SummarizeDetections(obs);
  const int n = std::max(1, obs.frames_flown);
  std::printf("  per frame: render %.1f ms (overlapped; waited %.1f ms), detect %.1f ms\n",
              times->render_ms / n, times->wait_ms / n, times->detect_ms / n);
  std::printf("  detection error vs analytic centre: %.3f px rms, %.3f px max over %d axes\n",
              det.error_px.rms, det.error_max_px, det.error_px.count);
  for (const auto& [cause, count] : det.misses) {
    std::printf("  missed: %s x%d\n", cause.c_str(), count);
  }
}

// The rendered flight's per-frame extras: times, --save-frames, the exporter.
void AddRenderedHooks(FlightJob& job, RenderedObservationSource& r, const fs::path& frames_dir,
                      bool save_frames, DatasetWriter* exporter, RenderTimes& times) {
  job.frame_image = [&r]() { return &r.last_frame().image; };
  job.on_frame = [&r, frames_dir, save_frames, exporter, &times](const FrameObservation& f) {
    times.render_ms += r.last_stats().render_ms;
    times.wait_ms += r.last_stats().wait_ms;
    times.detect_ms += r.last_stats().detect_ms;
    if (save_frames) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06d.png", f.frame_index);
      renderer::WritePng((frames_dir / name).string(), r.last_frame().image);
    }
    if (exporter)
      exporter->AddFrame(f.frame_index, f.time_s, r.last_frame().image, f.gimbal_reported);
  };
}

// Closes the exported dataset after --out is published.
void FinishExport(DatasetExport& e, const ScenarioFlightOptions& o, const scenes::Scenario& s,
                  const RenderedObservationSource& r, const ProgramInfo& program) {
  e.writer->Finish(s, r.navigation(),
                   "exported by geoloc " + program.version + " (" + program.source_revision +
                       "), seed " + std::to_string(o.seed) + ":\n  " + program.command_line);
  e.staged->Publish();
  std::cout << "exported the flight as a dataset to " << o.export_dir << " (geoloc estimate "
            << o.export_dir << " --out DIR)\n";
}

}  // namespace

std::string ScenarioFlightOptions::Check() const {
  if (scenario_path.empty()) return "the scenario file is not given";
  if (out_dir.empty()) return "--out is not given";
  if (mode == SourceMode::kRecorded) {
    return "--mode recorded is geoloc estimate's (a dataset); give auto, rendered or synthetic";
  }
  if (threads < 0 || threads > 1024) {
    return "--threads must be in [0, 1024] (0 = all cores; got " + std::to_string(threads) + ")";
  }
  return "";
}

scenes::RenderRegion RunRenderRegion(const scenes::Scenario& scenario, bool whole_frames) {
  if (whole_frames && scenario.render.region == scenes::RenderRegion::kDefault) {
    return scenes::RenderRegion::kFull;
  }
  return RenderedStudyRegion(scenario);
}

FlightResult RunScenarioFlight(const ScenarioFlightOptions& o, const ProgramInfo& program) {
  if (const std::string problem = o.Check(); !problem.empty()) throw scenes::InputError(problem);
  FlightJob job;
  job.command = "geoloc run";
  job.expectations = ParseExpectations(o.expectations, job.command);
  scenes::Scenario scenario = scenes::LoadScenario(o.scenario_path, o.overrides);
  CheckExpectationMethods(job.expectations, scenario.estimator.methods);
  job.mode = ResolveSourceMode(o.mode, scenario.has_world);
  CheckModeServes(o, scenario, job.mode);
  if (job.mode == SourceMode::kRendered) {
    scenario.render.region = RunRenderRegion(scenario, o.NeedsWholeFrames());
  }
  // Everything is written into a staging directory claimed now, before the
  // flight (a bad --out fails at once), and swapped in place of --out as one
  // unit at the end: a kill at any point leaves the old set or the new one.
  const std::vector<std::string> inputs = scenes::ScenarioInputPaths(o.scenario_path, scenario);
  FlightClaims claims = ClaimFlightOutputs(o.out_dir, o.junit_path, inputs);
  DatasetExport exported = ClaimExport(o, inputs);
  const fs::path frames_dir = fs::path(claims.staged->staging()) / "frames";
  if (o.save_frames) fs::create_directories(frames_dir);

  std::unique_ptr<RenderedObservationSource> rendered;
  std::unique_ptr<ObservationSource> synthetic;
  RenderTimes times;
  if (job.mode == SourceMode::kRendered) {
    rendered = MakeRenderedSource(scenario, o.seed, 0, o.threads);
    AddRenderedHooks(job, *rendered, frames_dir, o.save_frames, exported.writer.get(), times);
    job.source = rendered.get();
  } else {
    synthetic = std::make_unique<SyntheticObservationSource>(scenario, o.seed, 0);
    job.source = synthetic.get();
  }
  job.scenario = &scenario;
  job.claims = &claims;
  job.out_dir = o.out_dir;
  job.junit_path = o.junit_path;
  job.provenance = {program.version, program.source_revision, o.seed};
  job.junit_properties = {
      {"scenario", scenario.name},        {"source", scenario.source_path},
      {"mode", SourceModeName(job.mode)}, {"seed", std::to_string(o.seed)},
      {"version", program.version},       {"source_revision", program.source_revision}};
  job.scenario_text = scenes::OverriddenScenarioText(
      scenes::ReadInputFile(o.scenario_path, scenes::kMaxScenarioBytes, "scenario file"),
      o.scenario_path, o.overrides);
  job.extra_outputs = o.save_frames ? ",frames/" : "";
  job.progress = o.progress;
  const RenderTimes* shown = rendered ? &times : nullptr;
  job.print_summary = [&](const Observations& obs, const RunResult& result, double seconds) {
    PrintRunSummary(scenario, job.mode, obs, result, seconds, shown);
  };
  if (exported.writer) {
    job.after_publish = [&]() { FinishExport(exported, o, scenario, *rendered, program); };
  }
  return RunFlight(job);
}

}  // namespace geoloc::harness
