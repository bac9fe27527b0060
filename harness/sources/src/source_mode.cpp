#include "geoloc/harness/sources/source_mode.h"

#include <array>
#include <utility>

namespace geoloc::harness {
namespace {

constexpr std::array<std::pair<SourceMode, const char*>, 4> kNames{{
    {SourceMode::kAuto, "auto"},
    {SourceMode::kRendered, "rendered"},
    {SourceMode::kSynthetic, "synthetic"},
    {SourceMode::kRecorded, "recorded"},
}};

}  // namespace

const char* SourceModeName(SourceMode mode) {
  for (const auto& [m, name] : kNames) {
    if (m == mode) return name;
  }
  return "unknown";
}

std::optional<SourceMode> SourceModeFromName(const std::string& name) {
  for (const auto& [m, n] : kNames) {
    if (name == n) return m;
  }
  return std::nullopt;
}

std::vector<std::string> SourceModeNames(const std::vector<SourceMode>& modes) {
  std::vector<std::string> out;
  for (SourceMode m : modes) out.emplace_back(SourceModeName(m));
  return out;
}

SourceMode ResolveSourceMode(SourceMode mode, bool has_world) {
  if (mode != SourceMode::kAuto) return mode;
  return has_world ? SourceMode::kRendered : SourceMode::kSynthetic;
}

}  // namespace geoloc::harness
