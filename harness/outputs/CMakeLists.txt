# A run's files (run_outputs.h: detections, measurements and targets CSV,
# estimate.json, report.md), its map exports (geo_exports.h: GeoJSON, KML,
# CoT), the top view and the tables report pages share (report_tables.h).
geoloc_harness_module(outputs
  SOURCES src/geo_exports.cpp src/report_tables.cpp src/run_outputs.cpp src/top_view.cpp
  PUBLIC geoloc_harness_evaluation geoloc_harness_io nlohmann_json::nlohmann_json
  PRIVATE geoloc_geometry)
