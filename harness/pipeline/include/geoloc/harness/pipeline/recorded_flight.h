#pragma once
// `geoloc estimate`: a recorded (or exported) flight dataset end to end
// (docs/dataset-format.md). The frames are decoded and their AprilTags
// detected, each frame is matched to the navigation log by time, and
// RunFlight (flight.h) locates the target, as for `geoloc run`; the outputs
// are run's, scored against the dataset's truth when it has one, with the
// dataset block in estimate.json.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geoloc/harness/dataset/dataset.h"
#include "geoloc/harness/dataset/time_offset.h"
#include "geoloc/harness/pipeline/flight.h"

namespace geoloc::harness {

struct RecordedFlightOptions {
  std::string dataset;     // the dataset directory (holding dataset.yaml) or its manifest
  std::string out_dir;     // --out
  std::string junit_path;  // --junit; "" = none
  std::string frames_file, navigation_file, camera_file;  // override the manifest's; "" = its own
  std::vector<std::string> sets;                          // --set on the manifest
  std::vector<std::string> expectations;                  // --expect, as typed
  double time_offset_s = 0.0;                             // added to each frame's time
  bool check_time_offset = true;  // search for a camera-to-navigation offset
  // Called with the frames observed and the frame count after each frame.
  std::function<void(int done, int total)> progress;

  // "" when the options can run; else what is wrong, naming the option.
  std::string Check() const;
};

// What estimate.json says of the dataset beside run's keys: where each
// derived value came from, the time offset and, when `checked`, its check.
nlohmann::json DatasetBlock(const Dataset& dataset, const TimeOffsetFit& fit, bool checked);

// Reads the dataset, claims the outputs, flies and writes. Throws
// scenes::InputError on bad input (the dataset, --expect),
// OutputPathError / OutputError on outputs that cannot be claimed or written.
FlightResult RunRecordedFlight(const RecordedFlightOptions& options, const ProgramInfo& program);

}  // namespace geoloc::harness
