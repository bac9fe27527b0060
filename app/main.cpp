// geoloc: the command-line front end of the Geoloc testbed.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"Geoloc: end-to-end validation of UAV target geolocation (Zhang et al. 2018)"};
  app.require_subcommand(1);
  // Each runner returns -1 when its subcommand was not the one parsed.
  const std::vector<geoloc::app::CommandRunner> commands = {
      geoloc::app::AddMonteCarloCommand(app),
      geoloc::app::AddRunCommand(app),
      geoloc::app::AddRenderCommand(app),
      geoloc::app::AddCheckCommand(app),
  };
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& run : commands) {
      if (const int rc = run(); rc >= 0) return rc;
    }
  } catch (const std::exception& e) {
    std::cerr << "geoloc: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
