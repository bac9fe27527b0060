# The runs of a study (monte_carlo.h): one run as every process computes it
# (monte_carlo_run.h), the journal that makes a study resumable
# (run_journal.h), the distributor interface that MPI implements
# (run_distributor.h), and the paper's text tables (report.h).
geoloc_harness_module(montecarlo
  SOURCES src/monte_carlo.cpp src/monte_carlo_json.cpp src/monte_carlo_run.cpp src/report.cpp src/run_journal.cpp
  PUBLIC geoloc_harness_evaluation nlohmann_json::nlohmann_json
  PRIVATE geoloc_harness_io Threads::Threads)
