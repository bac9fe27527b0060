# The one generator for every simulated noise draw (docs/conventions.md,
# "Random numbers"): header-only, linked by the renderer's sensor and the
# harness's sensor simulator.
add_library(geoloc_random INTERFACE)
target_include_directories(geoloc_random INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(geoloc_random PROPERTIES EXPORT_NAME random)
