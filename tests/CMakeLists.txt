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
    string(REPLACE "/" "_" program geoloc_${module}_tests)  # harness/io: geoloc_harness_io_tests
    add_executable(${program} ${sources})
    target_link_libraries(${program} PRIVATE geoloc_test_support geoloc_warnings ${ARGN})
    gtest_discover_tests(${program} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

geoloc_module_tests(util geoloc_util)
geoloc_module_tests(geometry geoloc_geometry)
geoloc_module_tests(estimator geoloc_estimator geoloc_random)
# estimator/gimbal_noise_test.cpp checks the private ray model's gimbal
# Jacobian (estimator/src/ray_model.h, which takes Ceres' Jet) against
# finite differences.
target_include_directories(geoloc_estimator_tests PRIVATE ${PROJECT_SOURCE_DIR}/estimator/src)
target_link_libraries(geoloc_estimator_tests PRIVATE Ceres::ceres)
# scenes/flight_paths_loader_test.cpp checks latitude/longitude waypoints against
# GeographicLib's geodesic distances.
# scenes/terrain_test.cpp writes heightmaps with GDAL's writers and reads them
# with geoloc_heightmap_io.
geoloc_module_tests(scenes geoloc_scenes geoloc_opencv geoloc_geographiclib geoloc_heightmap_io
                    GDAL::GDAL)
# GCC 12 under -fsanitize=address warns maybe-uninitialized inside
# libstdc++'s <regex> (std::function's move in the NFA; GCC PR 105616, a
# false positive), which -Werror makes an error; the doc test parses the doc
# with std::regex.
if(GEOLOC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/scenes/scenario_doc_test.cpp PROPERTIES
                              COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# renderer/radiometry_test.cpp: both backends against the SunSky model's
# analytic grey level of a flat ground (through MakeFrameRenderer only).
geoloc_module_tests(renderer geoloc_renderer geoloc_harness_imaging geoloc_random ZLIB::ZLIB
                    TinyGLTF::TinyGLTF GDAL::GDAL)
# One program per harness module, from tests/harness/<module>/*.cpp. The
# image tier's (and the tests that fly rendered or read terrain files) link
# the image pipeline directly (no module to load: linked_imaging.h).
geoloc_module_tests(harness/io geoloc_harness_io)
geoloc_module_tests(harness/sources geoloc_harness)
geoloc_module_tests(harness/evaluation geoloc_harness_imaging geoloc_harness)
geoloc_module_tests(harness/montecarlo geoloc_harness_imaging geoloc_harness)
geoloc_module_tests(harness/outputs geoloc_harness)
geoloc_module_tests(harness/study geoloc_harness_imaging geoloc_harness)
geoloc_module_tests(harness/dataset geoloc_harness_imaging geoloc_harness)
geoloc_module_tests(harness/imaging geoloc_harness_imaging geoloc_harness)
geoloc_module_tests(harness/pipeline geoloc_harness_pipeline geoloc_harness)

# The layering of the source tree (docs/conventions.md, "The source tree"):
# every library includes only the public headers of those before it, and a
# private header only its own library's files; and the size rule of harness/
# and app/ (no function over 120 lines, no file over 500).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME geoloc_layering
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layering.py
                 ${PROJECT_SOURCE_DIR})
add_test(NAME geoloc_function_length
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/long_functions.py
                 ${PROJECT_SOURCE_DIR}/harness ${PROJECT_SOURCE_DIR}/app --max-lines 120
                 --max-file-lines 500)

# The command line on bad input: clear messages, non-zero exits, no outputs.
add_test(NAME geoloc_cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_input)

# `geoloc scenario check | new` (issue 16): the bundled scenes and templates
# are feasible, the issue's three failures exit 8 saying what to change and
# `geoloc run` fails on them in the same words.
add_test(NAME geoloc_cli_scenario_check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/scenario_check.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_scenario_check)

# Start-up (issue 14): --help and a synthetic montecarlo load no image
# library (the loader's trace), the image commands load geoloc_imaging.so,
# and without it they exit 7 naming the path.
add_test(NAME geoloc_cli_startup
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/startup.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_startup)

# The files other tools read (GeoJSON checked by python3-geojson, KML, CoT
# and JUnit parsed as XML), --expect's exit codes and --version.
add_test(NAME geoloc_cli_exports
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/exports.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_exports)

# Flight datasets: run --export-dataset, geoloc estimate on the export
# against geoloc run, the dataset errors, the time offset
# (docs/dataset-format.md).
add_test(NAME geoloc_cli_dataset
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/dataset.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_dataset)
set_tests_properties(geoloc_cli_dataset PROPERTIES TIMEOUT 900)

# Installing into a temporary prefix and as a Debian package (cmake/Install.cmake):
# the installed geoloc's --version, bundled scenarios and example dataset.
# The release build's: a package of sanitizer binaries is nothing anyone
# installs, and its commands run under the sanitizers in the other tests.
if(NOT GEOLOC_SANITIZE)
  add_test(NAME geoloc_cli_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_install)
  set_tests_properties(geoloc_cli_install PROPERTIES TIMEOUT 900)
endif()

# Interrupted work (SIGINT, SIGKILL at random points) resumes to the same
# bytes and never leaves a half-written --out. Rendered Monte Carlo in the
# release build; the sanitizer build, where rendering is slow, interrupts a
# synthetic one through the same journal and publishing code: 80 loiter runs
# (about 0.2 s a run there, 8 s a study on 2 threads) keep the kill points,
# drawn over 3/4 of the study, mostly inside it, with many runs in flight.
if(GEOLOC_SANITIZE)
  set(interrupt_study synthetic 80)
else()
  set(interrupt_study rendered 8)
endif()
add_test(NAME geoloc_cli_interrupt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_interrupt ${interrupt_study})
set_tests_properties(geoloc_cli_interrupt PROPERTIES TIMEOUT 1200)

# geoloc sweep and budget: SIGINT and SIGKILL mid-sweep (on the loiter; the
# cheaper overflight in the sanitizer build), then --resume, give
# a CSV byte-identical to an uninterrupted sweep with no run computed twice;
# the outputs' provenance; bad input (about 40 s in a release build).
if(GEOLOC_SANITIZE)
  set(sweep_scenario overflight)
else()
  set(sweep_scenario loiter)
endif()
add_test(NAME geoloc_cli_sweep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh $<TARGET_FILE:geoloc>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep ${sweep_scenario})
set_tests_properties(geoloc_cli_sweep PROPERTIES TIMEOUT 600)

# Studies over MPI ranks (issue 15): mpirun -n 2 against one process (a
# synthetic and a rendered Monte Carlo, a sweep) byte for byte, SIGKILL of
# a rank then --resume, a rank that throws (about 40 s in a release build).
# A build without MPI checks instead that mpirun gets a clear refusal.
if(GEOLOC_MPIEXEC)
  if(TARGET geoloc_distributed)
    set(mpi_test_mode distributed)
  else()
    set(mpi_test_mode refused)
  endif()
  # The sanitizer build, where rendering is slow, uses a synthetic study.
  if(GEOLOC_SANITIZE)
    set(mpi_test_study synthetic)
  else()
    set(mpi_test_study rendered)
  endif()
  add_test(NAME geoloc_cli_mpi
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi.sh $<TARGET_FILE:geoloc>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_mpi ${GEOLOC_MPIEXEC}
                   ${mpi_test_mode} ${mpi_test_study})
  set_tests_properties(geoloc_cli_mpi PROPERTIES TIMEOUT 600)
endif()

# report.html in headless Chromium (web/check_report.mjs): no console
# error, nothing loaded off the file, every figure drawn with the marks the
# other outputs' data points call for (about 90 s in a release build).
# Skipped when chromium is not installed. Not in the sanitizer build: the
# page's bytes are the release build's (the writer's code runs under the
# sanitizers in report_html_test and in every sweep, budget and run test
# that writes report.html), and the browser half is Chromium's.
if(NOT GEOLOC_SANITIZE)
  add_test(NAME geoloc_cli_report
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/report.sh $<TARGET_FILE:geoloc>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_report)
  set_tests_properties(geoloc_cli_report PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

# The renderer's acceptance grid end to end (108 tag views, AprilTag against
# the analytic pixels; about 3 s in a release build): `geoloc check` exits 4
# when a bound fails.
add_test(NAME geoloc_check_tag_grid COMMAND geoloc check)

# The sensor test checks the sensor's lane kernels (renderer/src/develop_lanes.h).
target_include_directories(geoloc_renderer_tests PRIVATE ${PROJECT_SOURCE_DIR}/renderer/src)

# The C++ example of README.md ("Using the estimator from C++"), compiled
# against geoloc_estimator and run, so that the README cannot drift from the
# API. The block between the marker comments is extracted at configure time
# (README.md is a configure dependency: editing it re-runs CMake), and the
# program exits 0 only when it recovers the yaw bias to 1e-6 rad.
set(readme ${PROJECT_SOURCE_DIR}/README.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${readme})
file(READ ${readme} readme_text)
string(FIND "${readme_text}" "<!-- example:estimator begin -->" example_begin)
string(FIND "${readme_text}" "<!-- example:estimator end -->" example_end)
if(example_begin EQUAL -1 OR example_end EQUAL -1 OR example_end LESS example_begin)
  message(FATAL_ERROR "README.md: the C++ example must lie between "
                      "'<!-- example:estimator begin -->' and '<!-- example:estimator end -->'")
endif()
math(EXPR example_length "${example_end} - ${example_begin}")
string(SUBSTRING "${readme_text}" ${example_begin} ${example_length} example_block)
string(FIND "${example_block}" "```cpp\n" fence_open)
string(FIND "${example_block}" "\n```" fence_close REVERSE)
if(fence_open EQUAL -1 OR fence_close EQUAL -1 OR fence_close LESS fence_open)
  message(FATAL_ERROR "README.md: the example markers must enclose one ```cpp fenced block")
endif()
math(EXPR code_begin "${fence_open} + 7")  # past "```cpp\n"
math(EXPR code_length "${fence_close} + 1 - ${code_begin}")
string(SUBSTRING "${example_block}" ${code_begin} ${code_length} example_code)
# Copied verbatim (no ${...} or @...@ substitution), and only when it
# changed, so that a re-configure does not rebuild it.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_example/extracted.cpp
     "// Extracted from README.md at configure time; edit it there.\n${example_code}")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/readme_example/extracted.cpp
               ${CMAKE_CURRENT_BINARY_DIR}/readme_example/readme_example.cpp COPYONLY)
add_executable(geoloc_readme_example
               ${CMAKE_CURRENT_BINARY_DIR}/readme_example/readme_example.cpp)
target_link_libraries(geoloc_readme_example PRIVATE geoloc_estimator geoloc_warnings)
# The exit status says whether the yaw bias came back; the output must be
# the README's too.
add_test(NAME geoloc_readme_example
         COMMAND bash -c "out=$(\"$0\") || { echo \"$out\"; exit 1; }; echo \"$out\"; \
grep -q '^61 GOI bearings: yaw bias 30.000000 deg, h -45.000000 m (ok)$' <<<\"$out\""
                 $<TARGET_FILE:geoloc_readme_example>)

# `ctest -j` starts the tests of highest COST first. A fresh clone (CI) has
# no timings of an earlier run (Testing/Temporary/CTestCostData.txt), and the
# command-line scripts, the longest tests of the sanitizer suite and
# registered last, would start last and run alone on one core at the end.
# Their rough seconds in the sanitizer build (the release build's report
# and install, which the sanitizer build does not run) put them first.
foreach(cost_test geoloc_cli_dataset:140 geoloc_cli_interrupt:90 geoloc_cli_mpi:70
                  geoloc_cli_report:90 geoloc_cli_install:60 geoloc_cli_sweep:50
                  geoloc_cli_exports:30 geoloc_cli_bad_input:20 geoloc_cli_scenario_check:10)
  string(REPLACE ":" ";" cost_test ${cost_test})
  list(GET cost_test 0 name)
  list(GET cost_test 1 seconds)
  if(TEST ${name})
    set_tests_properties(${name} PROPERTIES COST ${seconds})
  endif()
endforeach()

# The sanitizer build's command-line tests run with AddressSanitizer and
# UBSan but without LeakSanitizer: at the exit of a rendered `geoloc run`
# (the image module dlopen'ed, the renderer's worker threads alive) LSan's
# stop-the-world tracer crashed with SIGSEGV ("Tracer caught signal 11",
# 2026-12-15), failing runs whose outputs were complete. The gtest programs,
# which run the same code in-process, keep leak detection.
if(GEOLOC_SANITIZE)
  foreach(t geoloc_cli_bad_input geoloc_cli_exports geoloc_cli_dataset geoloc_cli_interrupt
            geoloc_cli_sweep geoloc_cli_startup geoloc_cli_scenario_check geoloc_check_tag_grid
            geoloc_cli_mpi)
    if(TEST ${t})
      set_tests_properties(${t} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
    endif()
  endforeach()
endif()
