// geoloc: the command-line front end of the Geoloc testbed.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "geoloc/harness/atomic_file.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/version.h"

int main(int argc, char** argv) {
  using namespace geoloc::app;
  CLI::App app{"Geoloc: end-to-end validation of UAV target geolocation (Zhang et al. 2018)"};
  app.require_subcommand(1);
  app.footer(kExitCodesHelp);
  // "geoloc 0.1.0 (5d19543-dirty)": the revision says which source built
  // it, for a bug report or a result to reproduce.
  app.set_version_flag("--version",
                       std::string("geoloc ") + kVersion + " (" + kSourceRevision + ")",
                       "Print the version and source revision, and exit");
  // Each runner returns -1 when its subcommand was not the one parsed.
  std::vector<CommandRunner> commands;
  for (CommandRunner (*add)(CLI::App&) :
       {AddMonteCarloCommand, AddRunCommand, AddEstimateCommand, AddRenderCommand, AddCheckCommand,
        AddSweepCommand, AddBudgetCommand}) {
    commands.push_back(add(app));
  }
  for (int i = 0; i < argc; ++i) {
    CommandLine() += (i ? " " : "") + std::string(i == 0 ? "geoloc" : argv[i]);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the help, or the error and a hint
    return rc == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const auto& run : commands) {
      if (const int rc = run(); rc >= 0) return rc;
    }
  } catch (const geoloc::harness::OutputPathError& e) {
    std::cerr << "geoloc: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const geoloc::harness::OutputError& e) {
    std::cerr << "geoloc: " << e.what() << "\n";
    return kExitOutput;
  } catch (const geoloc::scenes::InputError& e) {
    std::cerr << "geoloc: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "geoloc: out of memory (a bound on the input is missing: please report it with "
                 "the command line)\n";
    return kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "geoloc: internal error: " << e.what() << " (please report it)\n";
    return kExitInternal;
  }
  return kExitOk;
}
