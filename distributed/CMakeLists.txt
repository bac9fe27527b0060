# geoloc_distributed: a study's runs over the ranks of an MPI job
# (docs/distributed.md). Built when CMake finds MPI (OpenMPI from Debian:
# openmpi-bin libopenmpi-dev, scripts/install-deps.sh); the geoloc
# executable links it then, and without it runs every study in one process.
add_library(geoloc_distributed
  src/mpi_coordinator.cpp  # rank 0: hands runs out, takes records back
  src/mpi_job.cpp          # MPI_Init_thread .. MPI_Finalize
  src/mpi_protocol.cpp     # the messages, polled
  src/mpi_worker.cpp       # the other ranks: compute what they are handed
)
target_include_directories(geoloc_distributed PUBLIC include)
target_link_libraries(geoloc_distributed PUBLIC geoloc_harness
                      PRIVATE MPI::MPI_CXX Threads::Threads geoloc_warnings)
# The C API only: no MPI C++ bindings (deprecated, and they warn).
target_compile_definitions(geoloc_distributed PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
