#pragma once
// `geoloc run`: a scenario's flight, rendered and detected or projected
// analytically, through RunFlight (flight.h), with its own extras: the
// rendered frames as PNG (--save-frames) and the flight as a dataset
// (--export-dataset, docs/dataset-format.md).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/pipeline/flight.h"
#include "geoloc/harness/sources/source_mode.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

struct ScenarioFlightOptions {
  std::string scenario_path;              // the scenario YAML
  std::vector<std::string> overrides;     // --set KEY=VALUE, applied in order
  std::string out_dir;                    // --out
  std::string junit_path;                 // --junit; "" = none
  std::vector<std::string> expectations;  // --expect, as typed
  SourceMode mode = SourceMode::kAuto;    // auto, rendered or synthetic
  std::uint64_t seed = 1;                 // of the sensor noise
  int threads = 0;                        // render threads; 0 = all cores
  bool save_frames = false;               // --save-frames: out/frames/frame_NNNNNN.png
  std::string export_dir;                 // --export-dataset; "" = none
  NavPositionColumns export_position = NavPositionColumns::kNorthEastDown;  // --export-log
  // Called with the frames observed and the frame count after each frame.
  std::function<void(int done, int total)> progress;

  // "" when the options can run; else what is wrong, naming the option.
  std::string Check() const;
  // An output needs whole frames, not tag windows: --save-frames, --export-dataset.
  bool NeedsWholeFrames() const { return save_frames || !export_dir.empty(); }
};

// The region a rendered `geoloc run` traces: render.region when the scenario
// sets it; else kFull when an output needs whole frames
// (`whole_frames`: ScenarioFlightOptions::NeedsWholeFrames), else the
// rendered studies' rule (RenderedStudyRegion: kTags, kFull with OSMesa).
// The detections are those of full frames either way (docs/renderer.md,
// "Tag windows").
scenes::RenderRegion RunRenderRegion(const scenes::Scenario& scenario, bool whole_frames);

// Loads the scenario, claims the outputs, flies and writes. Throws
// scenes::InputError on bad input (options.Check(), the scenario, --expect,
// an option the mode cannot serve), OutputPathError / OutputError on
// outputs that cannot be claimed or written.
FlightResult RunScenarioFlight(const ScenarioFlightOptions& options, const ProgramInfo& program);

}  // namespace geoloc::harness
