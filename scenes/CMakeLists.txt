# Scenario description: YAML files, the camera model, truth trajectories
# (flight paths: line, arc, orbit, waypoints; attitude with wind, bank, jitter).
add_library(geoloc_scenes
  src/attitude_jitter.cpp
  src/camera_calibration_io.cpp
  src/camera_model.cpp
  src/camera_mount.cpp
  src/camera_mount_reader.cpp
  src/camera_pose.cpp
  src/checked_yaml.cpp
  src/dataset_manifest.cpp
  src/flight_reader.cpp
  src/input_file.cpp
  src/line_arc_path.cpp
  src/orbit_path.cpp
  src/path_segment.cpp
  src/scenario.cpp
  src/scenario_loader.cpp
  src/scenario_path.cpp
  src/scenario_printer.cpp
  src/trajectory.cpp
  src/waypoint_path.cpp
)
target_include_directories(geoloc_scenes PUBLIC include)
target_link_libraries(geoloc_scenes
  PUBLIC geoloc_geometry Eigen3::Eigen
  PRIVATE geoloc_opencv yaml-cpp geoloc_random geoloc_geographiclib geoloc_warnings)
