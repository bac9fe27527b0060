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
  src/geo_exports.cpp
  src/geodetic.cpp
  src/imaging_module.cpp
  src/monte_carlo.cpp
  src/report.cpp
  src/run_journal.cpp
  src/run_outputs.cpp
  src/sensor_simulator.cpp
  src/statistics.cpp
  src/sweep.cpp
  src/synthetic_source.cpp
  src/time_offset.cpp
)
target_include_directories(geoloc_harness PUBLIC include)
target_link_libraries(geoloc_harness
  PUBLIC geoloc_estimator geoloc_scenes geoloc_random nlohmann_json::nlohmann_json
  PRIVATE geoloc_geographiclib Threads::Threads ZLIB::ZLIB ${CMAKE_DL_LIBS} geoloc_warnings)

add_library(geoloc_harness_imaging
  src/apriltag_detector.cpp
  src/dataset_reader.cpp
  src/dataset_writer.cpp
  src/linked_imaging.cpp
  src/recorded_source.cpp
  src/rendered_source.cpp
  src/source_config.cpp
  src/tag_grid_check.cpp
)
target_include_directories(geoloc_harness_imaging PUBLIC include)
target_link_libraries(geoloc_harness_imaging
  PUBLIC geoloc_harness geoloc_renderer
  PRIVATE geoloc_geographiclib Threads::Threads geoloc_warnings apriltag::apriltag
          apriltag::apriltag-utils)
