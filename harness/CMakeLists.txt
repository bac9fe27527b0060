# The pipeline: fly, simulate sensors, (render, detect,) estimate, score.
#
# Two libraries, so that a command that forms no image loads no image
# library (harness/imaging_module.h):
#  * geoloc_harness, the synthetic core: flights, sensors, the synthetic
#    source, evaluation, Monte Carlo, sweeps, budgets, journals, outputs.
#    It links no renderer, AprilTag, OpenImageIO, Embree or OSMesa and
#    includes no renderer header; rendered runs reach the image pipeline
#    only through Imaging(), which loads the geoloc_imaging module (app/)
#    on first use.
#  * geoloc_harness_imaging: what needs images: the rendered and recorded
#    sources, the AprilTag detector, datasets (frames are images), the tag
#    grid check. Linked into the geoloc_imaging module, and directly into
#    the tests and benchmarks.
add_library(geoloc_harness
  src/atomic_file.cpp
  src/budget.cpp
  src/csv_table.cpp
  src/detection_stats.cpp
  src/estimator_config.cpp
  src/evaluation.cpp
  src/feasibility.cpp
  src/geo_exports.cpp
  src/geodetic.cpp
  src/imaging_module.cpp
  src/journal_checksum.cpp
  src/monte_carlo.cpp
  src/monte_carlo_run.cpp  # one run, as every process of a distributed study computes it
  src/report.cpp
  src/run_journal.cpp
  src/run_outputs.cpp
  src/sensor_simulator.cpp
  src/statistics.cpp
  src/study_figures.cpp  # a sweep's or budget's points: the figures as JSON
  src/study_journal.cpp  # the study journal directory
  src/study_outputs.cpp  # sweep.json, sweep.csv, the text table
  src/study_runner.cpp   # RunStudy: the points in turn
  src/study_text.cpp
  src/sweep_axes.cpp     # --vary and the grid
  src/synthetic_source.cpp
  src/terrain_model.cpp  # the terrain baseline's model, the shared-plane error
  src/time_offset.cpp
  src/html_report.cpp
  src/top_view.cpp
  src/report_tables.cpp
  src/study_report.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
)
target_include_directories(geoloc_harness PUBLIC include)
target_link_libraries(geoloc_harness
  PUBLIC geoloc_estimator geoloc_scenes geoloc_random nlohmann_json::nlohmann_json
  PRIVATE geoloc_geographiclib Threads::Threads ZLIB::ZLIB ${CMAKE_DL_LIBS} geoloc_warnings)

add_library(geoloc_harness_imaging
  src/apriltag_detector.cpp
  src/dataset_reader.cpp
  src/dataset_writer.cpp
  src/frame_pipeline.cpp
  src/linked_imaging.cpp
  src/recorded_source.cpp
  src/rendered_source.cpp
  src/run_report_html.cpp  # frame crops: renderer image I/O (PNG data URIs)
  src/source_config.cpp
  src/tag_grid_check.cpp
)
target_include_directories(geoloc_harness_imaging PUBLIC include)
target_link_libraries(geoloc_harness_imaging
  PUBLIC geoloc_harness geoloc_renderer
  PRIVATE geoloc_geographiclib Threads::Threads geoloc_warnings apriltag::apriltag
          apriltag::apriltag-utils geoloc_heightmap_io)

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
