// geoloc: the command-line front end of the Geoloc testbed.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "exit_codes.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/montecarlo/run_distributor.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/version.h"
#include "imaging_commands.h"
#include "study_session.h"

namespace {

// The subcommand named on the command line: the first argument that is not
// an option ("" when there is none).
std::string NamedCommand(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] != '-') return argv[i];
  }
  return "";
}

}  // namespace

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
  for (int i = 0; i < argc; ++i) {
    CommandLine() += (i ? " " : "") + std::string(i == 0 ? "geoloc" : argv[i]);
  }
  // The image commands come from the geoloc_imaging module, loaded only
  // when one of them is named (the first argument that is not an option:
  // geoloc's own options, --help and --version, take no value). Otherwise
  // they are listed by name and description alone, and nothing of the
  // image pipeline is loaded.
  const std::string named = NamedCommand(argc, argv);
  const ImagingCommands* imaging = nullptr;
  for (const CommandInfo& c : {kRunCommand, kEstimateCommand, kRenderCommand, kCheckCommand}) {
    if (named == c.name) {
      try {
        imaging = static_cast<const ImagingCommands*>(geoloc::harness::Imaging().app_commands);
      } catch (const geoloc::harness::ImagingModuleError& e) {
        std::cerr << "geoloc " << named << ": " << e.what() << "\n";
        return kExitMissingPart;
      }
      if (!imaging) {
        std::cerr << "geoloc " << named << ": the image module has no commands (a build "
                  << "defect: please report it)\n";
        return kExitInternal;
      }
      imaging->set_command_line(CommandLine());
    }
  }
  // Each runner returns -1 when its subcommand was not the one parsed.
  std::vector<CommandRunner> commands;
  auto image_command = [&](CommandRunner (*const ImagingCommands::*add)(CLI::App&),
                           const CommandInfo& info) {
    if (imaging) return (imaging->*add)(app);
    app.add_subcommand(info.name, info.description)->allow_extras();
    return CommandRunner([] { return -1; });  // never parsed: named, it loads the module
  };
  commands.push_back(AddMonteCarloCommand(app));
  commands.push_back(image_command(&ImagingCommands::add_run, kRunCommand));
  commands.push_back(image_command(&ImagingCommands::add_estimate, kEstimateCommand));
  commands.push_back(image_command(&ImagingCommands::add_render, kRenderCommand));
  commands.push_back(image_command(&ImagingCommands::add_check, kCheckCommand));
  commands.push_back(AddSweepCommand(app));
  commands.push_back(AddBudgetCommand(app));
  commands.push_back(AddScenarioCommand(app));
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
  } catch (const geoloc::harness::ImagingModuleError& e) {  // a rendered montecarlo, sweep, budget
    std::cerr << "geoloc: " << e.what() << "\n";
    return kExitMissingPart;
  } catch (const MissingMpiError& e) {  // started by mpirun or srun, built without MPI
    std::cerr << e.what() << "\n";
    return kExitMissingPart;
  } catch (const geoloc::harness::DistributedError& e) {
    std::cerr << "geoloc: " << e.what() << "\n";
    return kExitRankFailed;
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
