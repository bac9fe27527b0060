# One flight end to end, the steps `geoloc run` and `geoloc estimate` share
# (flight.h: the observations, estimation and scoring, the success rule, the
# outputs, the --expect outcomes and their JUnit report, expectations.h),
# and each command's own: a scenario's rendered or synthetic flight with its
# frames and dataset export (scenario_flight.h), a recorded dataset's with
# its time-offset check (recorded_flight.h). The image tier: it links the
# rendered and recorded sources.
geoloc_harness_module(pipeline
  SOURCES src/expectations.cpp src/flight.cpp src/recorded_flight.cpp src/scenario_flight.cpp
  PUBLIC geoloc_harness_imaging geoloc_harness_dataset geoloc_harness_outputs
  PRIVATE geoloc_harness_montecarlo geoloc_harness_io geoloc_util)
