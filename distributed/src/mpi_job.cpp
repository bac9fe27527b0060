#include "geoloc/distributed/mpi_job.h"

#include <iostream>
#include <stdexcept>

#include "mpi_coordinator.h"
#include "mpi_protocol.h"

namespace geoloc::distributed {

MpiJob::MpiJob() {
  int provided = 0;
  protocol::Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided),
                  "MPI_Init_thread");
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error(
        "this MPI library gives no MPI_THREAD_SERIALIZED (a rank's threads take turns calling "
        "MPI); use OpenMPI from Debian (openmpi-bin libopenmpi-dev)");
  }
  // Errors come back as codes, reported with what failed, not as an abort.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (rank_ == 0) coordinator_ = std::make_unique<Coordinator>(size_);
}

MpiJob::~MpiJob() {
  if (coordinator_) {
    try {
      coordinator_->Finish();
    } catch (const std::exception& e) {
      // The other ranks may wait for work forever: end the job.
      std::cerr << "geoloc: rank 0 could not stop the other ranks: " << e.what() << "\n";
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
  }
  MPI_Finalize();
}

harness::RunDistributor* MpiJob::coordinator() { return coordinator_.get(); }

}  // namespace geoloc::distributed
