#pragma once
// Was this process started as one of several by an MPI launcher (mpirun,
// mpiexec, srun)? Read from the environment each launcher sets for its
// processes, so that a build without MPI can refuse instead of running K
// copies of the study that write the same files (docs/distributed.md).
#include <algorithm>
#include <cstdlib>
#include <string>

namespace geoloc::app {

// The number of processes the launcher started (1 when none did).
inline long LaunchedProcesses() {
  auto read = [](const char* name) -> long {
    const char* v = std::getenv(name);
    if (!v || !*v) return 0;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    return *end == '\0' && n > 0 ? n : 0;
  };
  long n = 0;
  // OpenMPI's mpirun; PMI (MPICH's hydra, Slurm's pmi2); MPICH's hydra.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"}) {
    n = std::max(n, read(name));
  }
  // srun: a job step's tasks (SLURM_STEP_ID is set for steps, not for the
  // batch script itself, which runs once).
  if (std::getenv("SLURM_STEP_ID") && read("SLURM_STEP_NUM_TASKS") > 0) {
    n = std::max(n, read("SLURM_STEP_NUM_TASKS"));
  }
  return n > 0 ? n : 1;
}

}  // namespace geoloc::app
