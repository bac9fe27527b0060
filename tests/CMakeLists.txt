include(GoogleTest)

add_library(geoloc_test_support INTERFACE)
target_include_directories(geoloc_test_support INTERFACE support)
target_link_libraries(geoloc_test_support INTERFACE GTest::gmock GTest::gtest_main Eigen3::Eigen)
target_compile_definitions(geoloc_test_support INTERFACE
  GEOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One test program per module, named for it.
function(geoloc_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(sources)
    add_executable(geoloc_${module}_tests ${sources})
    target_link_libraries(geoloc_${module}_tests PRIVATE geoloc_test_support geoloc_warnings ${ARGN})
    gtest_discover_tests(geoloc_${module}_tests DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

geoloc_module_tests(geometry geoloc_geometry)
geoloc_module_tests(estimator geoloc_estimator geoloc_random)
geoloc_module_tests(scenes geoloc_scenes geoloc_opencv)
# renderer/radiometry_test.cpp: both backends against the SunSky model's
# analytic grey level of a flat ground (through MakeFrameRenderer only).
geoloc_module_tests(renderer geoloc_renderer geoloc_harness geoloc_random ZLIB::ZLIB TinyGLTF::TinyGLTF)
geoloc_module_tests(harness geoloc_harness)
# The `geoloc run --expect` evaluator is app code, compiled into its test.
geoloc_module_tests(app geoloc_harness)
target_sources(geoloc_app_tests PRIVATE ${PROJECT_SOURCE_DIR}/app/expectations.cpp)
target_include_directories(geoloc_app_tests PRIVATE ${PROJECT_SOURCE_DIR}/app)

# The command line on bad input: clear messages, non-zero exits, no outputs.
add_test(NAME geoloc_cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_input)

# The files other tools read (GeoJSON checked by python3-geojson, KML, CoT
# and JUnit parsed as XML), --expect's exit codes and --version.
add_test(NAME geoloc_cli_exports
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/exports.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_exports)

# Interrupted work (SIGINT, SIGKILL at random points) resumes to the same
# bytes and never leaves a half-written --out. Rendered Monte Carlo in the
# release build; the sanitizer build, where rendering is slow, interrupts a
# synthetic one through the same journal and publishing code.
if(GEOLOC_SANITIZE)
  set(interrupt_study synthetic 200)
else()
  set(interrupt_study rendered 8)
endif()
add_test(NAME geoloc_cli_interrupt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_interrupt ${interrupt_study})
set_tests_properties(geoloc_cli_interrupt PROPERTIES TIMEOUT 1200)

# The renderer's acceptance grid end to end (108 tag views, AprilTag against
# the analytic pixels; about 3 s in a release build): `geoloc check` exits 4
# when a bound fails.
add_test(NAME geoloc_check_tag_grid COMMAND geoloc check)

# The sensor test checks the sensor's lane kernels (renderer/src/sensor_lanes.h).
target_include_directories(geoloc_renderer_tests PRIVATE ${PROJECT_SOURCE_DIR}/renderer/src)
