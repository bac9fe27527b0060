# Where a run's observations come from (observation.h): the sensor simulator
# (GPS, barometer, biased AHRS, pixel noise), the source modes and their
# names (source_mode.h), the synthetic source that
# projects the GOI and targets analytically, the estimators' configuration
# from a scenario (estimator_config.h), and the entry table of the image
# module (imaging_module.h) through which rendered sources are made.
geoloc_harness_module(sources
  SOURCES src/estimator_config.cpp src/imaging_module.cpp src/sensor_simulator.cpp
          src/source_mode.cpp src/synthetic_source.cpp
  PUBLIC geoloc_estimator geoloc_scenes geoloc_random
  PRIVATE geoloc_geometry ${CMAKE_DL_LIBS})
