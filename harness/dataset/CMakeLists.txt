# Recorded flights (docs/dataset-format.md): the reader (dataset.h), the
# writer of `geoloc run --export-dataset`, and the camera-to-navigation time
# offset search (time_offset.h). Frames are images: the image tier.
geoloc_harness_module(dataset
  SOURCES src/dataset_reader.cpp src/dataset_writer.cpp src/navigation_reader.cpp
          src/time_offset.cpp
  PUBLIC geoloc_harness_evaluation geoloc_renderer
  PRIVATE geoloc_harness_io geoloc_geometry)
