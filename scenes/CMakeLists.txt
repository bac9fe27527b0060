# Scenario description: YAML files, the camera model, truth trajectories.
add_library(geoloc_scenes
  src/camera_calibration_io.cpp
  src/camera_model.cpp
  src/camera_pose.cpp
  src/checked_yaml.cpp
  src/dataset_manifest.cpp
  src/input_file.cpp
  src/scenario.cpp
  src/scenario_loader.cpp
  src/scenario_path.cpp
  src/scenario_printer.cpp
  src/trajectory.cpp
)
target_include_directories(geoloc_scenes PUBLIC include)
target_link_libraries(geoloc_scenes
  PUBLIC geoloc_geometry Eigen3::Eigen
  PRIVATE geoloc_opencv yaml-cpp geoloc_warnings)
