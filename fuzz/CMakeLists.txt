# libFuzzer targets for the input readers (docs/testing.md), built in the
# "asan" preset's tree (clang++, GEOLOC_SANITIZE=ON, GEOLOC_FUZZ=ON) beside
# the sanitizer test suite, so that CI compiles the sanitized libraries once
# for both; scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GEOLOC_FUZZ needs clang++ (libFuzzer): cmake --preset asan")
endif()

# Our libraries get libFuzzer's coverage instrumentation (without its main),
# so that the fuzzer sees the branches of the readers it drives, not just
# those of the harness. The test programs of the same tree link them too:
# the sanitizer runtime defines the coverage callbacks as no-ops there. Third-party libraries (yaml-cpp, tinygltf,
# OpenImageIO) are Debian's and uninstrumented.
foreach(lib geoloc_util geoloc_estimator geoloc_scenes geoloc_heightmap_io geoloc_renderer
            ${GEOLOC_HARNESS_MODULES})
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# The temporary-file and PNG CRC helpers, compiled once for the targets.
add_library(geoloc_fuzz_util OBJECT fuzz_util.cpp)
target_compile_options(geoloc_fuzz_util PRIVATE -fsanitize=fuzzer-no-link -Werror)
target_link_libraries(geoloc_fuzz_util PRIVATE geoloc_warnings)

function(geoloc_fuzz_target name)
  add_executable(${name} ${name}.cpp $<TARGET_OBJECTS:geoloc_fuzz_util>)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer -Werror)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE geoloc_warnings ${ARGN})
endfunction()

geoloc_fuzz_target(scenario_loader_fuzz geoloc_scenes)
geoloc_fuzz_target(gltf_fuzz geoloc_renderer geoloc_scenes)
geoloc_fuzz_target(texture_fuzz geoloc_renderer geoloc_scenes)
# The heightmap reader (GDAL), as a scenario's world.ground.file is read.
geoloc_fuzz_target(heightmap_fuzz geoloc_heightmap_io geoloc_scenes)
# ReadDataset lives in the image half of the harness (harness/CMakeLists.txt).
geoloc_fuzz_target(dataset_fuzz geoloc_harness_imaging geoloc_harness geoloc_renderer geoloc_scenes)

# Builds the five and nothing else (scripts/fuzz.sh).
add_custom_target(geoloc_fuzz DEPENDS scenario_loader_fuzz gltf_fuzz texture_fuzz heightmap_fuzz
                                      dataset_fuzz)
