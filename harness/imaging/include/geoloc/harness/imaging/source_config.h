#pragma once
// Where the scenario's `detector:` block becomes the rendered source's
// options, and the one way a rendered source is made, for `geoloc run` and
// `geoloc montecarlo` (the image module's table, linked_imaging.cpp) alike.
#include <cstdint>
#include <memory>

#include "geoloc/harness/imaging/rendered_source.h"
#include "geoloc/scenes/scenario.h"

namespace geoloc::harness {

RenderedSourceOptions RenderedSourceOptionsFor(const scenes::Scenario& scenario,
                                               int render_threads);

// Run `run_index` of `seed` rendered with RenderedSourceOptionsFor(scenario,
// render_threads) (0 threads = all cores). Throws as the
// RenderedObservationSource constructor does.
std::unique_ptr<RenderedObservationSource> MakeRenderedSource(const scenes::Scenario& scenario,
                                                              std::uint64_t seed,
                                                              std::uint64_t run_index,
                                                              int render_threads);

}  // namespace geoloc::harness
