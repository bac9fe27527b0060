# The libraries as a CMake package, as COLMAP installs its own: the public
# headers of every module (its include/ tree) in include/, the static
# libraries in lib/, and lib/cmake/Geoloc/ with GeolocConfig.cmake,
# GeolocConfigVersion.cmake and GeolocTargets.cmake, so that a project
# outside the tree builds with
#   find_package(Geoloc REQUIRED)
#   target_link_libraries(my_program PRIVATE Geoloc::estimator)
# (CMAKE_PREFIX_PATH naming the install prefix). Targets are Geoloc::<name>
# for geoloc_<name> (EXPORT_NAME): util, random, geometry, estimator,
# scenes, heightmap_io, renderer, harness_<module> and harness (the synthetic
# core). The in-tree wrappers geoloc_opencv and geoloc_geographiclib go with
# them, and geoloc_warnings, installed empty: the static libraries name them
# as link-only dependencies. The executable's MPI layer (geoloc_distributed)
# is not part of the package.
include(CMakePackageConfigHelpers)

set(GEOLOC_PACKAGE_TARGETS
    geoloc_warnings geoloc_opencv geoloc_geographiclib
    geoloc_util geoloc_random geoloc_geometry geoloc_estimator geoloc_scenes geoloc_heightmap_io
    geoloc_renderer ${GEOLOC_HARNESS_MODULES} geoloc_harness)
set(GEOLOC_PACKAGE_INCLUDE_DIRS util random geometry estimator scenes renderer)
foreach(module IN LISTS GEOLOC_HARNESS_MODULES)
  string(REPLACE "geoloc_harness_" "harness/" dir ${module})
  list(APPEND GEOLOC_PACKAGE_INCLUDE_DIRS ${dir})
endforeach()
set(GEOLOC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Geoloc)

install(TARGETS ${GEOLOC_PACKAGE_TARGETS} EXPORT GeolocTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(dir IN LISTS GEOLOC_PACKAGE_INCLUDE_DIRS)
  install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT Development FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT GeolocTargets NAMESPACE Geoloc:: FILE GeolocTargets.cmake
        DESTINATION ${GEOLOC_INSTALL_CMAKEDIR} COMPONENT Development)
configure_package_config_file(cmake/GeolocConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/package/GeolocConfig.cmake
                              INSTALL_DESTINATION ${GEOLOC_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/GeolocConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/GeolocConfig.cmake
              ${PROJECT_BINARY_DIR}/package/GeolocConfigVersion.cmake
        DESTINATION ${GEOLOC_INSTALL_CMAKEDIR} COMPONENT Development)
