# The command line, in two parts (harness/sources/imaging_module.h):
#  * geoloc, the executable: main.cpp and the commands that form no image
#    (montecarlo, sweep, budget). It links the synthetic core only
#    (geoloc_harness), so that it starts without loading the image
#    libraries.
#  * geoloc_imaging.so, a module beside it that main.cpp (run, estimate,
#    render, check) and RunMonteCarlo (rendered mode) load on first use:
#    the image commands, geoloc_harness_pipeline and _imaging and the renderer, with
#    Embree, OSMesa, OpenImageIO, AprilTag and OpenCV. It exports one
#    symbol, geoloc_imaging_module_v1; the rest is hidden.
add_executable(geoloc main.cpp montecarlo_command.cpp sweep_command.cpp budget_command.cpp
               study_command.cpp study_session.cpp scenario_command.cpp)
target_link_libraries(geoloc PRIVATE geoloc_harness CLI11::CLI11 ZLIB::ZLIB geoloc_warnings)
# The studies over MPI ranks (docs/distributed.md), when CMake found MPI.
if(TARGET geoloc_distributed)
  target_link_libraries(geoloc PRIVATE geoloc_distributed)
  target_compile_definitions(geoloc PRIVATE GEOLOC_HAVE_MPI=1)
else()
  target_compile_definitions(geoloc PRIVATE GEOLOC_HAVE_MPI=0)
endif()
target_compile_definitions(geoloc PRIVATE GEOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# geoloc/version.h: configure_file'd by the top-level CMakeLists.txt.
target_include_directories(geoloc PRIVATE ${PROJECT_BINARY_DIR}/generated)

add_library(geoloc_imaging MODULE imaging_module_entry.cpp run_command.cpp estimate_command.cpp
                                  render_command.cpp check_command.cpp)
set_target_properties(geoloc_imaging PROPERTIES PREFIX "" OUTPUT_NAME geoloc_imaging
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(geoloc_imaging PRIVATE geoloc_harness_pipeline geoloc_harness_imaging
                      geoloc_harness CLI11::CLI11 ZLIB::ZLIB
                      geoloc_warnings)
# Our static libraries' symbols stay inside the module (--exclude-libs), and
# a module with an unresolved symbol fails here, not at dlopen (-z defs).
# Not under clang's sanitizers: clang links the sanitizer runtime (and its
# coverage callbacks) into executables only, and a module takes them from
# the executable that loads it.
target_link_options(geoloc_imaging PRIVATE -Wl,--exclude-libs,ALL)
if(NOT (GEOLOC_SANITIZE AND CMAKE_CXX_COMPILER_ID MATCHES "Clang"))
  target_link_options(geoloc_imaging PRIVATE -Wl,-z,defs)
endif()
target_compile_definitions(geoloc_imaging PRIVATE GEOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(geoloc_imaging PRIVATE ${PROJECT_BINARY_DIR}/generated)
# Building geoloc builds the module it loads.
add_dependencies(geoloc geoloc_imaging)
