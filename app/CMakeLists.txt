add_executable(geoloc main.cpp montecarlo_command.cpp run_command.cpp render_command.cpp check_command.cpp
               estimate_command.cpp expectations.cpp sweep_command.cpp budget_command.cpp study_command.cpp)
target_link_libraries(geoloc PRIVATE geoloc_harness CLI11::CLI11 ZLIB::ZLIB geoloc_warnings)
target_compile_definitions(geoloc PRIVATE GEOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# geoloc/version.h: configure_file'd by the top-level CMakeLists.txt.
target_include_directories(geoloc PRIVATE ${PROJECT_BINARY_DIR}/generated)
