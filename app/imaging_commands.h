#pragma once
// The commands that form or read images (run, estimate, render, check)
// live in the geoloc_imaging module with the image pipeline
// (harness/imaging_module.h); main.cpp loads it only when one of them is
// named. Their names and one-line descriptions are here, so that `geoloc
// --help` lists them without loading anything.
#include <CLI/CLI.hpp>
#include <string>

#include "commands.h"

namespace geoloc::app {

struct CommandInfo {
  const char* name;
  const char* description;
};

inline constexpr CommandInfo kRunCommand{
    "run", "One flight: observe, calibrate, locate the target, score; write the outputs"};
inline constexpr CommandInfo kEstimateCommand{
    "estimate",
    "A recorded flight dataset: detect, calibrate, locate the target, score against its truth; "
    "write run's outputs (docs/dataset-format.md)"};
inline constexpr CommandInfo kRenderCommand{
    "render", "Render a scenario's camera frames (truth poses) with JSON sidecars"};
inline constexpr CommandInfo kCheckCommand{
    "check", "Image trust: AprilTag detections on rendered tags against the analytic pixels"};

// ImagingModule::app_commands of the module geoloc loads.
struct ImagingCommands {
  // The module keeps its own copy of CommandLine() (its code is linked
  // into it, not shared with the executable): main hands the line over.
  void (*set_command_line)(const std::string& line) = nullptr;
  CommandRunner (*add_run)(CLI::App& app) = nullptr;
  CommandRunner (*add_estimate)(CLI::App& app) = nullptr;
  CommandRunner (*add_render)(CLI::App& app) = nullptr;
  CommandRunner (*add_check)(CLI::App& app) = nullptr;
};

}  // namespace geoloc::app
