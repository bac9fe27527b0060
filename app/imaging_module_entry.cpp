// The one symbol geoloc_imaging.so exports (harness/imaging_module.h): the
// harness's rendered source and the app's image commands. Everything else
// in the module is hidden (app/CMakeLists.txt), so its copies of geoloc's
// code and its libraries never mix with the executable's.
#include "commands.h"
#include "geoloc/harness/imaging/linked_imaging.h"
#include "imaging_commands.h"

namespace {

using namespace geoloc;

const app::ImagingCommands& Commands() {
  static const app::ImagingCommands commands = [] {
    app::ImagingCommands c;
    c.set_command_line = [](const std::string& line) { app::CommandLine() = line; };
    c.add_run = app::AddRunCommand;
    c.add_estimate = app::AddEstimateCommand;
    c.add_render = app::AddRenderCommand;
    c.add_check = app::AddCheckCommand;
    return c;
  }();
  return commands;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) const harness::ImagingModule*
geoloc_imaging_module_v1() {
  static const harness::ImagingModule module = [] {
    harness::ImagingModule m = harness::LinkedImagingModule();
    m.app_commands = &Commands();
    return m;
  }();
  return &module;
}
