# The conventions every module shares (docs/conventions.md): rotations of the
# navigation, body and camera frames, rigid transforms named for their
# direction, and the timing of sampled streams. Pure Eigen; the one target
# of ours that the estimator, the scenes and the renderer all use.
add_library(geoloc_geometry
  src/frame_timing.cpp
  src/rigid3.cpp
  src/rotation.cpp
)
target_include_directories(geoloc_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(geoloc_geometry PROPERTIES EXPORT_NAME geometry)
target_link_libraries(geoloc_geometry PUBLIC Eigen3::Eigen PRIVATE geoloc_warnings)
