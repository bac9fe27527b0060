#include "geoloc/harness/sources/imaging_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <system_error>

#ifndef GEOLOC_MODULE_FROM_BIN
#define GEOLOC_MODULE_FROM_BIN "../lib/geoloc"
#endif

namespace geoloc::harness {
namespace {

std::mutex& LoadMutex() {
  static std::mutex m;
  return m;
}

const ImagingModule*& Loaded() {
  static const ImagingModule* module = nullptr;
  return module;
}

const ImagingModule* Load() {
  const std::vector<std::string> paths = ImagingModuleSearchPaths();
  std::string tried;
  for (const std::string& path : paths) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      tried += "\n  " + path + ": no such file";
      continue;
    }
    // RTLD_LOCAL: the module's libraries stay its own; RTLD_NOW: a missing
    // library is reported here, not at the first frame.
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      throw ImagingModuleError("the image module " + path +
                               " cannot be loaded: " + (why ? why : "unknown error") +
                               "; reinstall geoloc, or rebuild the geoloc_imaging target");
    }
    using Entry = const ImagingModule* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kImagingModuleEntry));
    const ImagingModule* module = entry ? entry() : nullptr;
    if (!module || module->abi != kImagingModuleAbi || !module->make_rendered_source) {
      throw ImagingModuleError("the image module " + path + " is not this geoloc's (no " +
                               kImagingModuleEntry + " of interface version " +
                               std::to_string(kImagingModuleAbi) +
                               "); reinstall geoloc, or rebuild the geoloc_imaging target");
    }
    return module;
  }
  throw ImagingModuleError(std::string("the image module ") + kImagingModuleFile +
                           " (rendering, image files, AprilTag detection) is missing; looked for:" +
                           tried + "\nreinstall geoloc, or build the geoloc_imaging target");
}

}  // namespace

std::vector<std::string> ImagingModuleSearchPaths() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path dir = ec ? fs::current_path(ec) : exe.parent_path();
  return {(dir / kImagingModuleFile).lexically_normal().string(),
          (dir / GEOLOC_MODULE_FROM_BIN / kImagingModuleFile).lexically_normal().string()};
}

void ProvideImagingModule(const ImagingModule* module) {
  std::lock_guard<std::mutex> lock(LoadMutex());
  Loaded() = module;
}

const ImagingModule& Imaging() {
  std::lock_guard<std::mutex> lock(LoadMutex());
  if (!Loaded()) Loaded() = Load();
  return *Loaded();
}

}  // namespace geoloc::harness
