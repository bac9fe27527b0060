#pragma once
// Where a run's frames come from, and the one table of its names: the words
// the command line takes (--mode) and the outputs print (estimate.json's
// "mode", the reports, the JUnit properties).
#include <optional>
#include <string>
#include <vector>

namespace geoloc::harness {

enum class SourceMode {
  kAuto,       // rendered for a scenario with a world, else synthetic (ResolveSourceMode)
  kRendered,   // every frame rendered and its AprilTags detected
  kSynthetic,  // the GOI and targets projected analytically, pixel noise added
  kRecorded,   // a recorded flight's frames (geoloc estimate, dataset.h)
};

// "auto", "rendered", "synthetic", "recorded".
const char* SourceModeName(SourceMode mode);
// The mode named `name` (SourceModeName's words); nullopt for any other.
std::optional<SourceMode> SourceModeFromName(const std::string& name);
// The names of `modes`, for a --mode option's choices and its messages.
std::vector<std::string> SourceModeNames(const std::vector<SourceMode>& modes);
// kAuto resolved for a scenario (`has_world`: Scenario::has_world); any
// other mode as given.
SourceMode ResolveSourceMode(SourceMode mode, bool has_world);

}  // namespace geoloc::harness
