# The pipeline: fly, simulate sensors, (render, detect,) estimate, score.
add_library(geoloc_harness
  src/apriltag_detector.cpp
  src/atomic_file.cpp
  src/csv_table.cpp
  src/dataset_reader.cpp
  src/dataset_writer.cpp
  src/estimator_config.cpp
  src/geodetic.cpp
  src/geo_exports.cpp
  src/monte_carlo.cpp
  src/report.cpp
  src/run_journal.cpp
  src/sensor_simulator.cpp
  src/statistics.cpp
  src/evaluation.cpp
  src/synthetic_source.cpp
  src/run_outputs.cpp
  src/recorded_source.cpp
  src/rendered_source.cpp
  src/detection_stats.cpp
  src/source_config.cpp
  src/tag_grid_check.cpp
  src/sweep.cpp
  src/budget.cpp
  src/time_offset.cpp
  src/html_report.cpp
  src/top_view.cpp
  src/run_report_html.cpp
  src/report_tables.cpp
  src/study_report.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
)
target_include_directories(geoloc_harness PUBLIC include)
target_link_libraries(geoloc_harness
  PUBLIC geoloc_estimator geoloc_scenes geoloc_renderer geoloc_random nlohmann_json::nlohmann_json
  PRIVATE geoloc_geographiclib Threads::Threads ZLIB::ZLIB geoloc_warnings apriltag::apriltag
          apriltag::apriltag-utils)

# The report's JavaScript (html_report.h), embedded from web/node_modules
# (web/package.json, installed by scripts/install-deps.sh with npm ci).
set(GEOLOC_NODE_MODULES ${PROJECT_SOURCE_DIR}/web/node_modules)
set(vega_packages vega vega-lite vega-embed)
set(vega_inputs "")
foreach(package IN LISTS vega_packages)
  foreach(file build/${package}.min.js package.json)
    if(NOT EXISTS ${GEOLOC_NODE_MODULES}/${package}/${file})
      message(FATAL_ERROR "${GEOLOC_NODE_MODULES}/${package}/${file} is missing: the HTML "
                          "reports inline it. Run scripts/install-deps.sh (or: npm ci --prefix "
                          "${PROJECT_SOURCE_DIR}/web), then configure again.")
    endif()
    list(APPEND vega_inputs ${GEOLOC_NODE_MODULES}/${package}/${file})
  endforeach()
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
          "-DPACKAGES=${vega_packages}" -DNODE_MODULES=${GEOLOC_NODE_MODULES}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedScripts.cmake
  DEPENDS ${vega_inputs} ${PROJECT_SOURCE_DIR}/cmake/EmbedScripts.cmake
  COMMENT "Embedding Vega, Vega-Lite and vega-embed for report.html"
  VERBATIM)
# Half a megabyte in one literal: more than the C standard's minimum, which
# -Wpedantic warns about; GCC and Clang take it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-overlength-strings
  INCLUDE_DIRECTORIES ${CMAKE_CURRENT_SOURCE_DIR}/src)
