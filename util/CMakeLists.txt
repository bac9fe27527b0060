# Text helpers every layer shares (text.h): trimming, XML/HTML escaping.
# Nothing of ours below it.
add_library(geoloc_util src/text.cpp)
target_include_directories(geoloc_util PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(geoloc_util PRIVATE geoloc_warnings)
set_target_properties(geoloc_util PROPERTIES EXPORT_NAME util)
