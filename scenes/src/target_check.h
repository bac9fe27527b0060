#pragma once
// Scenario::Check's part for the targets (target_check.cpp), private to
// geoloc_scenes.
#include <string>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

// The targets' names, positions, tracks and shot times against a flight of
// `duration_s`. Empty when valid; otherwise the key and the fix.
std::string CheckTargets(const Scenario& s, double duration_s);

// The world's role: target tags against the targets they mark: each target
// has exactly one, where the target starts; a moving target's tag rides a
// level track over a plane ground. Empty when valid.
std::string CheckTargetTags(const Scenario& s);

}  // namespace geoloc::scenes
