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
)
target_include_directories(geoloc_harness PUBLIC include)
target_link_libraries(geoloc_harness
  PUBLIC geoloc_estimator geoloc_scenes geoloc_renderer geoloc_random nlohmann_json::nlohmann_json
  PRIVATE geoloc_geographiclib Threads::Threads ZLIB::ZLIB geoloc_warnings apriltag::apriltag
          apriltag::apriltag-utils)
