# One run's estimation and scoring (evaluation.h: every method, the CRLB,
# NEES, the targets at every frame), the feasibility analysis that says why a
# run failed (feasibility.h), the terrain baseline's model, and detection
# statistics.
geoloc_harness_module(evaluation
  SOURCES src/detection_stats.cpp src/evaluation.cpp src/evaluation_methods.cpp src/feasibility.cpp
          src/feasibility_warnings.cpp src/statistics.cpp src/terrain_model.cpp
  PUBLIC geoloc_harness_sources
  PRIVATE geoloc_geometry)
