file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE geoloc_harness_imaging geoloc_harness benchmark::benchmark geoloc_warnings)
  target_compile_definitions(${name} PRIVATE GEOLOC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The loiter altitude stage against its former formulation, kept with the tests.
target_include_directories(loiter_altitude_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/estimator)
# The MPI scale-out launches the geoloc executable under mpirun.
target_compile_definitions(mpi_scaling_bench PRIVATE GEOLOC_BINARY="$<TARGET_FILE:geoloc>"
                           GEOLOC_MPIEXEC="${GEOLOC_MPIEXEC}"
                           GEOLOC_BENCH_HAVE_MPI=$<BOOL:$<TARGET_EXISTS:geoloc_distributed>>)
add_dependencies(mpi_scaling_bench geoloc)
