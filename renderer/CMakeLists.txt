# Headless image formation (Embree ray tracer; OSMesa backend to come).
add_library(geoloc_renderer
  src/embree_device.cpp
)
target_include_directories(geoloc_renderer PUBLIC include)
target_link_libraries(geoloc_renderer
  PUBLIC geoloc_scenes Eigen3::Eigen
  PRIVATE embree TBB::tbb PkgConfig::OSMESA OpenImageIO::OpenImageIO TinyGLTF::TinyGLTF
          apriltag::apriltag geoloc_warnings)
