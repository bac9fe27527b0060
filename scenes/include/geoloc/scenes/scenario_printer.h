#pragma once
// A scenario written back as YAML with every key, the defaults filled in and
// each value's unit in a comment: what `geoloc scenario check` shows as the
// resolved scenario. The text loads (LoadScenarioFromString) to the same
// scenario; the camera is written in its explicit form (fx_px, fy_px,
// cx_px, cy_px), which is what fov_deg resolves to.
#include <string>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

std::string PrintResolvedScenario(const Scenario& scenario);

}  // namespace geoloc::scenes
