# The one generator for every simulated noise draw (docs/conventions.md,
# "Random numbers"): header-only, linked by the renderer's sensor and the
# harness's sensor simulator.
add_library(geoloc_random INTERFACE)
target_include_directories(geoloc_random INTERFACE include)
