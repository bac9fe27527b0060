# Headless image formation: an Embree ray tracer (docs/renderer.md).
add_library(geoloc_renderer
  src/apriltag_family.cpp
  src/camera.cpp
  src/embree_device.cpp
  src/film.cpp
  src/frame_renderer.cpp
  src/gltf_model.cpp
  src/image_io.cpp
  src/integrator.cpp
  src/osmesa_context.cpp
  src/osmesa_renderer.cpp
  src/renderer.cpp
  src/scenario_renderer.cpp
  src/sensor.cpp
  src/sensor_lanes.cpp
  src/tag_view.cpp
  src/texture.cpp
  src/texture_lanes.cpp
  src/world.cpp
)
target_include_directories(geoloc_renderer PUBLIC include)
target_link_libraries(geoloc_renderer
  PUBLIC geoloc_scenes geoloc_estimator Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE embree TBB::tbb PkgConfig::OSMESA OpenImageIO::OpenImageIO TinyGLTF::TinyGLTF
          apriltag::apriltag apriltag::apriltag-utils geoloc_random geoloc_warnings)
