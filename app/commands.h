#pragma once
// Each geoloc subcommand registers itself on the CLI11 app and returns the
// function that runs it once parsed. One file per command.
#include <CLI/CLI.hpp>
#include <functional>

namespace geoloc::app {

using CommandRunner = std::function<int()>;

// `geoloc montecarlo`: the synthetic Monte Carlo (Tables II-V).
CommandRunner AddMonteCarloCommand(CLI::App& app);

// `geoloc run`: one flight end to end, with its output files.
CommandRunner AddRunCommand(CLI::App& app);

// `geoloc render`: a scenario's camera frames as PNGs with JSON sidecars.
CommandRunner AddRenderCommand(CLI::App& app);

}  // namespace geoloc::app
