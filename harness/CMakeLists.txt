# The pipeline: fly, simulate sensors, (render, detect,) estimate, score,
# write. One folder a concept, one static library a folder, each with its
# public headers (include/geoloc/harness/<module>/) and its private ones
# (src/). The order below is the only order they depend in:
#
#   io          staged files and directories, CSV tables, checksums, the HTML page
#   sources     observations, the sensor simulator, the synthetic source, the
#               estimators' configuration, the image module's entry table
#   evaluation  estimation and scoring of a run, feasibility, detection statistics
#   montecarlo  the runs of a study, their journal and distribution, the text tables
#   outputs     a run's files: CSV, estimate.json, report.md, GeoJSON/KML/CoT, top view
#   study       sweeps and budgets, their journal, outputs and report.html
#   dataset     recorded flights: reader, writer, the time-offset search
#   imaging     what needs images: the AprilTag detector, the frame pipeline,
#               the rendered and recorded sources, the tag grid check, a run's
#               report.html with its frame crops
#   pipeline    one flight end to end (geoloc run, geoloc estimate): the
#               observations, estimation, outputs, --expect and JUnit
#
# The modules up to study form the synthetic core: they link no renderer,
# AprilTag, OpenImageIO, Embree or OSMesa, and reach the image pipeline only
# through Imaging() (sources/imaging_module.h), which loads the
# geoloc_imaging module (app/) on first use. dataset, imaging and pipeline
# are linked into that module, and directly into the tests and benchmarks.
function(geoloc_harness_module name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;PUBLIC;PRIVATE")
  add_library(geoloc_harness_${name} ${arg_SOURCES})
  target_include_directories(geoloc_harness_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(geoloc_harness_${name} PUBLIC ${arg_PUBLIC}
                        PRIVATE geoloc_warnings ${arg_PRIVATE})
  set_target_properties(geoloc_harness_${name} PROPERTIES EXPORT_NAME harness_${name})
endfunction()

set(GEOLOC_HARNESS_MODULES io sources evaluation montecarlo outputs study dataset imaging pipeline)
list(TRANSFORM GEOLOC_HARNESS_MODULES PREPEND geoloc_harness_)
set(GEOLOC_HARNESS_MODULES ${GEOLOC_HARNESS_MODULES} PARENT_SCOPE)
add_subdirectory(io)
add_subdirectory(sources)
add_subdirectory(evaluation)
add_subdirectory(montecarlo)
add_subdirectory(outputs)
add_subdirectory(study)
add_subdirectory(dataset)
add_subdirectory(imaging)
add_subdirectory(pipeline)

# The synthetic core, for programs that want all of it (app/'s geoloc, tests).
add_library(geoloc_harness INTERFACE)
target_link_libraries(geoloc_harness INTERFACE geoloc_harness_io geoloc_harness_sources
  geoloc_harness_evaluation geoloc_harness_montecarlo geoloc_harness_outputs
  geoloc_harness_study)
set_target_properties(geoloc_harness PROPERTIES EXPORT_NAME harness)
