#pragma once
// Where the scenario's `detector:` block becomes the rendered source's
// options, one place for `geoloc run` and `geoloc montecarlo`.
#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

RenderedSourceOptions RenderedSourceOptionsFor(const scenes::Scenario& scenario,
                                               int render_threads);

}  // namespace geoloc::harness
