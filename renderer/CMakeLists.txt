# Headless image formation (docs/renderer.md): one frame set-up (the scene
# mesh, the camera rays, the poses, the sidecar) under two peer backends,
# the Embree ray tracer (embree_*) and the OSMesa rasteriser (osmesa_*).
add_library(geoloc_renderer
  src/apriltag_family.cpp
  src/camera.cpp
  src/develop.cpp
  src/develop_lanes.cpp
  src/embree_device.cpp
  src/embree_frame_renderer.cpp
  src/embree_packet_kernels.cpp
  src/embree_scene.cpp
  src/embree_tracer.cpp
  src/film.cpp
  src/frame_renderer.cpp
  src/frame_setup.cpp
  src/gltf_model.cpp
  src/gltf_terrain.cpp
  src/image_io.cpp
  src/integrator.cpp
  src/osmesa_context.cpp
  src/osmesa_frame_renderer.cpp
  src/osmesa_passes.cpp
  src/osmesa_scene.cpp
  src/occlusion_bvh.cpp
  src/osmesa_shadow_map.cpp
  src/scene_mesh.cpp
  src/sun_sky.cpp
  src/tag_view.cpp
  src/tag_windows.cpp
  src/texture.cpp
  src/texture_lanes.cpp
)
target_include_directories(geoloc_renderer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(geoloc_renderer PROPERTIES EXPORT_NAME renderer)
target_link_libraries(geoloc_renderer
  PUBLIC geoloc_scenes geoloc_geometry Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE embree TBB::tbb PkgConfig::OSMESA OpenImageIO::OpenImageIO TinyGLTF::TinyGLTF
          geoloc_heightmap_io
          apriltag::apriltag apriltag::apriltag-utils geoloc_random geoloc_warnings)
