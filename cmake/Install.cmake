# Installing geoloc (GNUInstallDirs): the command, the bundled scenes and
# example dataset with the assets their worlds name (at the same place
# relative to them, so that ../../assets/... still resolves), and the docs;
# CPack makes a Debian package of the same files.
#   cmake --install build/release --prefix /usr/local
#   cpack -G DEB --config build/release/CPackConfig.cmake
include(GNUInstallDirs)

install(TARGETS geoloc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The image module that geoloc loads for the commands that form images
# (harness/sources/imaging_module.h), and where geoloc looks for it.
set(GEOLOC_INSTALL_MODULEDIR ${CMAKE_INSTALL_LIBDIR}/geoloc)
install(TARGETS geoloc_imaging LIBRARY DESTINATION ${GEOLOC_INSTALL_MODULEDIR})
file(RELATIVE_PATH GEOLOC_MODULE_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_PREFIX}/${GEOLOC_INSTALL_MODULEDIR}")
target_compile_definitions(geoloc_harness_sources PRIVATE GEOLOC_MODULE_FROM_BIN="${GEOLOC_MODULE_FROM_BIN}")
set(GEOLOC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/geoloc)
install(DIRECTORY scenes/paper scenes/tags scenes/datasets scenes/templates scenes/studies
        DESTINATION ${GEOLOC_INSTALL_DATADIR}/scenes
        PATTERN make.sh EXCLUDE)  # remakes the example from a source tree
install(DIRECTORY assets/ DESTINATION ${GEOLOC_INSTALL_DATADIR}/assets
        FILES_MATCHING PATTERN "*.png" PATTERN "*.gltf")
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# report.html inlines Vega, Vega-Lite and vega-embed from the binary
# (harness/CMakeLists.txt embeds them; nothing to install for that); their
# BSD-3-Clause licences go with the binary that carries them.
foreach(package vega vega-lite vega-embed)
  install(FILES web/node_modules/${package}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR}/third_party
          RENAME ${package}.LICENSE)
endforeach()

# Where an installed geoloc finds its data (app/data_files.h): this path,
# relative to the directory of the executable.
file(RELATIVE_PATH GEOLOC_DATA_FROM_BIN "${CMAKE_INSTALL_FULL_BINDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/geoloc")
target_compile_definitions(geoloc_imaging PRIVATE GEOLOC_DATA_FROM_BIN="${GEOLOC_DATA_FROM_BIN}")
# and `geoloc scenario new`, in the executable, its templates.
target_compile_definitions(geoloc PRIVATE GEOLOC_DATA_FROM_BIN="${GEOLOC_DATA_FROM_BIN}")

include(cmake/InstallPackage.cmake)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME geoloc)
set(CPACK_PACKAGE_VENDOR "Geoloc")
set(CPACK_PACKAGE_CONTACT "Geoloc maintainers <geoloc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "End-to-end testbed for UAV target geolocation (Zhang et al., IEEE TIE 2018)")
set(CPACK_PACKAGE_DESCRIPTION
    "geoloc flies simulated UAV flights over rendered AprilTag scenes, or reads recorded flight "
    "datasets, and estimates the AHRS yaw bias, the relative altitude and the target position.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # geoloc_VERSION_ARCH.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: from the libraries geoloc links (dpkg-shlibdeps)
# The package is the command and its data: the install's default component.
# The headers, static libraries and CMake package (component Development,
# cmake/InstallPackage.cmake) are for `cmake --install` only.
set(CPACK_INSTALL_CMAKE_PROJECTS "${PROJECT_BINARY_DIR};${PROJECT_NAME};Unspecified;/")
include(CPack)
