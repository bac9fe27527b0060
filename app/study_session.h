#pragma once
// The processes a study command (montecarlo, sweep, budget) runs on: this
// one alone, or the ranks of an MPI job when an MPI launcher started it and
// geoloc was built with MPI (geoloc_distributed, docs/distributed.md). Rank
// 0 runs the command as a single process does, sharing the runs through
// distributor(); the other ranks only compute runs, through Serve().
#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "geoloc/harness/montecarlo/run_distributor.h"
#include "geoloc/harness/montecarlo/run_journal.h"

namespace geoloc::app {

// Launched by mpirun or srun, but built without MPI: the message says how to
// get the MPI build. main() exits kExitMissingPart.
class MissingMpiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RankPlan {  // what a rank other than 0 computes (geoloc_distributed's WorkerPlan)
  std::function<harness::RunRecord(int task, int run)> compute;
  int slots = 1;  // runs at once
};

// --threads as a count: 0 is every core.
inline int ResolvedThreads(int threads) {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

class StudySession {
 public:
  // Starts MPI when a launcher started several processes (mpi_launcher.h).
  // Throws MissingMpiError when one did and this build has no MPI.
  explicit StudySession(const std::string& who);
  ~StudySession();
  StudySession(const StudySession&) = delete;
  StudySession& operator=(const StudySession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool coordinator() const { return rank_ == 0; }
  // Rank 0 of several: where RunMonteCarlo hands runs to; else null.
  harness::RunDistributor* distributor() const;
  // Ranks > 0: computes the runs rank 0 hands out until it is done; returns
  // the exit code. An exception from `setup` or outside a run is reported to
  // rank 0 and rethrown.
  int Serve(const std::function<RankPlan()>& setup, const std::atomic<bool>* stop);

 private:
  struct Job;
  std::string who_;
  std::unique_ptr<Job> job_;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace geoloc::app
