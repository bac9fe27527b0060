# The paper's method and better ones: math on Eigen over geoloc_geometry's
# rotations and frames (Ceres Solver, private, for the joint estimator and
# the target fusion); nothing above geometry.
add_library(geoloc_estimator
  src/status.cpp
  src/geolocation_equation.cpp
  src/yaw_bias_wls.cpp
  src/overflight_altitude.cpp
  src/loiter_altitude.cpp
  src/calibration.cpp
  src/target_geolocation.cpp
  src/ray_model.cpp
  src/consistency.cpp
  src/cramer_rao.cpp
  src/joint_estimator.cpp
  src/target_fusion.cpp
  src/terrain_geolocation.cpp
)
target_include_directories(geoloc_estimator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(geoloc_estimator PROPERTIES EXPORT_NAME estimator)
target_link_libraries(geoloc_estimator PUBLIC geoloc_geometry Eigen3::Eigen PRIVATE geoloc_warnings Ceres::ceres)
