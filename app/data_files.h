#pragma once
// The data geoloc ships (assets, bundled scenes): beside an installed
// executable, at GEOLOC_DATA_FROM_BIN from its directory (cmake/Install.cmake:
// <prefix>/bin/geoloc -> <prefix>/share/geoloc); else, for a build-tree
// binary, in the source tree it was built from.
#include <filesystem>
#include <string>
#include <system_error>

namespace geoloc::app {

inline std::string DataFile(const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / GEOLOC_DATA_FROM_BIN / relative;
    if (fs::exists(installed, ec)) return installed.lexically_normal().string();
  }
  return (fs::path(GEOLOC_SOURCE_DIR) / relative).string();
}

}  // namespace geoloc::app
