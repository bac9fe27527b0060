# Accuracy studies: a sweep over a grid of scenario values (sweep.h) and the
# error budget (budget.h), their journal directory, outputs and report.html.
geoloc_harness_module(study
  SOURCES src/budget.cpp src/study_figures.cpp src/study_journal.cpp src/study_outputs.cpp
          src/study_report.cpp src/study_runner.cpp src/study_text.cpp src/sweep_axes.cpp
  PUBLIC geoloc_harness_montecarlo
  PRIVATE geoloc_harness_outputs geoloc_harness_io nlohmann_json::nlohmann_json)
