#include "study_session.h"

#include <unistd.h>

#include <iostream>

#include "mpi_launcher.h"
#if GEOLOC_HAVE_MPI
#include "geoloc/distributed/mpi_job.h"
#endif

namespace geoloc::app {

#if GEOLOC_HAVE_MPI
struct StudySession::Job {
  distributed::MpiJob mpi;
};
#else
struct StudySession::Job {};
#endif

StudySession::StudySession(const std::string& who) : who_(who) {
  const long launched = LaunchedProcesses();
  if (launched <= 1) return;  // one process: no MPI at all
#if GEOLOC_HAVE_MPI
  job_ = std::make_unique<Job>();
  rank_ = job_->mpi.rank();
  size_ = job_->mpi.size();
  // One write, so that the ranks' lines do not interleave.
  std::cerr << who + ": rank " + std::to_string(rank_) + " of " + std::to_string(size_) + " (pid " +
                   std::to_string(::getpid()) + ", " +
                   (rank_ == 0 ? "coordinates: journal, outputs and runs" : "computes runs") +
                   ")\n";
#else
  throw MissingMpiError(
      who + ": started as one of " + std::to_string(launched) +
      " processes by an MPI launcher (mpirun, srun), but this geoloc was built without MPI, so "
      "each process would run the whole study and write the same files. Install OpenMPI "
      "(apt-get install openmpi-bin libopenmpi-dev, or bash scripts/install-deps.sh), run cmake "
      "again (it prints \"MPI found: studies run over mpirun\") and rebuild; or run geoloc "
      "without mpirun (docs/distributed.md)");
#endif
}

StudySession::~StudySession() = default;

harness::RunDistributor* StudySession::distributor() const {
#if GEOLOC_HAVE_MPI
  if (job_ && size_ > 1 && rank_ == 0) return job_->mpi.coordinator();
#endif
  return nullptr;
}

int StudySession::Serve(const std::function<RankPlan()>& setup, const std::atomic<bool>* stop) {
#if GEOLOC_HAVE_MPI
  const long computed = job_->mpi.Serve(
      [&setup] {
        const RankPlan plan = setup();
        return distributed::WorkerPlan{plan.compute, plan.slots};
      },
      stop);
  std::cerr << who_ + ": rank " + std::to_string(rank_) + " computed " + std::to_string(computed) +
                   " run(s)\n";
  return 0;
#else
  (void)setup;
  (void)stop;
  throw std::logic_error("StudySession::Serve without MPI");
#endif
}

}  // namespace geoloc::app
