# Every third-party dependency, each through its own CMake config or
# pkg-config (names checked on Debian 12: ../shared/notes/debian-dependencies.md).
# All are found here, once, so that modules only link targets.
find_package(PkgConfig REQUIRED)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)                       # Eigen3::Eigen
find_package(embree 3 REQUIRED)                                   # embree
find_package(TBB REQUIRED)                                        # TBB::tbb
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)         # PkgConfig::OSMESA
find_package(OpenImageIO REQUIRED)                                # OpenImageIO::OpenImageIO
find_package(apriltag REQUIRED)                                   # apriltag::apriltag
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)   # ${OpenCV_LIBS}
find_package(TinyGLTF REQUIRED)                                   # TinyGLTF::TinyGLTF
find_package(nlohmann_json 3 REQUIRED)                            # nlohmann_json::nlohmann_json
find_package(yaml-cpp REQUIRED)                                   # yaml-cpp
find_package(CLI11 REQUIRED)                                      # CLI11::CLI11
find_package(Ceres REQUIRED)                                      # Ceres::ceres
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)                                       # ZLIB::ZLIB (crc32 of journal records)
find_package(GDAL CONFIG REQUIRED)                                # GDAL::GDAL (heightmap terrain files)

# MPI (optional): studies over the ranks of an MPI job (distributed/,
# docs/distributed.md). OpenMPI from Debian: openmpi-bin libopenmpi-dev.
set(GEOLOC_HAVE_MPI OFF)
if(GEOLOC_MPI)
  find_package(MPI COMPONENTS CXX)                                # MPI::MPI_CXX
  if(MPI_CXX_FOUND)
    set(GEOLOC_HAVE_MPI ON)
    message(STATUS "MPI found: studies run over mpirun (MPI ${MPI_CXX_VERSION})")
  else()
    message(STATUS "MPI not found: studies run in one process (install openmpi-bin "
                   "libopenmpi-dev and configure again for mpirun)")
  endif()
endif()
find_program(GEOLOC_MPIEXEC NAMES mpirun mpiexec)

# GeographicLib ships a Find module but no config on Debian.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)                              # ${GeographicLib_LIBRARIES}
add_library(geoloc_geographiclib INTERFACE)
target_include_directories(geoloc_geographiclib SYSTEM INTERFACE ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(geoloc_geographiclib INTERFACE ${GeographicLib_LIBRARIES})
set_target_properties(geoloc_geographiclib PROPERTIES EXPORT_NAME geographiclib)

add_library(geoloc_opencv INTERFACE)
target_include_directories(geoloc_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(geoloc_opencv INTERFACE ${OpenCV_LIBS})
set_target_properties(geoloc_opencv PROPERTIES EXPORT_NAME opencv)

if(GEOLOC_BUILD_TESTS)
  find_package(GTest REQUIRED)                                    # GTest::gtest_main, GTest::gmock
endif()
if(GEOLOC_BUILD_BENCH)
  find_package(benchmark REQUIRED)                                # benchmark::benchmark
endif()
