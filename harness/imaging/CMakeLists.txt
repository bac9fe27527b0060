# What needs images: the AprilTag detector (apriltag_detector.h), the frame
# pipeline that renders and detects in parallel (frame_pipeline.h), the
# rendered and recorded observation sources, the image module's table filled
# in by a program that links this library (linked_imaging.h), the tag grid
# check of `geoloc check`, and a run's report.html with its frame crops.
geoloc_harness_module(imaging
  SOURCES src/apriltag_detector.cpp src/detection_match.cpp src/frame_pipeline.cpp src/linked_imaging.cpp
          src/recorded_source.cpp src/rendered_source.cpp src/run_report_html.cpp
          src/source_config.cpp src/tag_grid_check.cpp
  PUBLIC geoloc_harness_dataset geoloc_harness_outputs geoloc_renderer
  PRIVATE geoloc_harness_io geoloc_geometry Threads::Threads apriltag::apriltag
          apriltag::apriltag-utils geoloc_heightmap_io nlohmann_json::nlohmann_json)
