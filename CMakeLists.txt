cmake_minimum_required(VERSION 3.25)
project(geoloc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GEOLOC_WERROR "Treat compiler warnings as errors" OFF)
option(GEOLOC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GEOLOC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GEOLOC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GEOLOC_FUZZ "Build the libFuzzer targets in fuzz/ (clang++; the asan preset)" OFF)
option(GEOLOC_MPI "Build the MPI studies (geoloc_distributed) when MPI is found" ON)

# Position-independent code throughout: our static libraries are linked
# into the geoloc_imaging module as well as into the executable (app/). No
# semantic interposition: the module hides their symbols and an executable's
# cannot be interposed, so calls within a library may still be inlined.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

# Warnings for our targets only (third-party headers are SYSTEM includes).
# Installed empty (Geoloc::warnings, a link-only dependency of the exported
# static libraries): a program built against the package picks its own.
add_library(geoloc_warnings INTERFACE)
target_compile_options(geoloc_warnings INTERFACE
                       "$<BUILD_INTERFACE:-Wall;-Wextra;-Wpedantic;$<$<BOOL:${GEOLOC_WERROR}>:-Werror>>")
set_target_properties(geoloc_warnings PROPERTIES EXPORT_NAME warnings)
if(GEOLOC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(GEOLOC_SANITIZE=1)  # lets the slowest end-to-end tests skip
endif()

include(cmake/Dependencies.cmake)

# The source revision `geoloc --version` and estimate.json report: what git
# says of the tree at configure time ("-dirty" with uncommitted changes;
# re-run cmake to refresh it), or "unknown" outside a git checkout.
set(GEOLOC_SOURCE_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  RESULT_VARIABLE git_result OUTPUT_VARIABLE git_revision ERROR_QUIET
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(git_result EQUAL 0 AND NOT git_revision STREQUAL "")
    # A tag may hold '"' (git refuses '\\' in names); it becomes a C++ string.
    string(REPLACE "\"" "\\\"" GEOLOC_SOURCE_REVISION "${git_revision}")
  endif()
endif()
configure_file(app/version.h.in ${PROJECT_BINARY_DIR}/generated/geoloc/version.h @ONLY)

include(GNUInstallDirs)
add_subdirectory(util)
add_subdirectory(random)
add_subdirectory(geometry)
add_subdirectory(estimator)
add_subdirectory(scenes)
add_subdirectory(renderer)
add_subdirectory(harness)
if(GEOLOC_HAVE_MPI)
  add_subdirectory(distributed)
endif()
add_subdirectory(app)
include(cmake/Install.cmake)

if(GEOLOC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GEOLOC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(GEOLOC_FUZZ)
  add_subdirectory(fuzz)
endif()
