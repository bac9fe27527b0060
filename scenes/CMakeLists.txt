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
  src/enum_names.cpp
  src/flight_reader.cpp
  src/geodetic.cpp
  src/input_file.cpp
  src/line_arc_path.cpp
  src/message_number.cpp
  src/orbit_path.cpp
  src/path_segment.cpp
  src/scenario.cpp
  src/scenario_loader.cpp
  src/scenario_path.cpp
  src/scenario_printer.cpp
  src/tag_geometry.cpp
  src/target_check.cpp
  src/target_reader.cpp
  src/target_track.cpp
  src/terrain.cpp
  src/terrain_line_of_sight.cpp
  src/terrain_mesh.cpp
  src/trajectory.cpp
  src/waypoint_path.cpp
)
target_include_directories(geoloc_scenes PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(geoloc_scenes PROPERTIES EXPORT_NAME scenes)
target_link_libraries(geoloc_scenes
  PUBLIC geoloc_geometry geoloc_util Eigen3::Eigen
  PRIVATE geoloc_opencv yaml-cpp geoloc_random geoloc_geographiclib geoloc_warnings)

# The heightmap terrain reader (GDAL: 16-bit PNG/TIFF, GeoTIFF), apart from
# geoloc_scenes so that the commands that read no heightmap load no GDAL:
# the image module links it (OpenImageIO pulls GDAL in there already).
add_library(geoloc_heightmap_io src/heightmap_reader.cpp)
target_include_directories(geoloc_heightmap_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(geoloc_heightmap_io PROPERTIES EXPORT_NAME heightmap_io)
target_link_libraries(geoloc_heightmap_io PUBLIC geoloc_scenes PRIVATE GDAL::GDAL geoloc_warnings)
