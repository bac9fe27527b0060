#pragma once
// A study's processes as the ranks of an MPI job (docs/distributed.md).
// Rank 0 coordinates: it runs the command as a single process would, with
// its own threads, and hands runs out to the other ranks as they ask
// (dynamically: rendered runs differ in length); each finished run comes
// back as its journal record, which rank 0 journals as it arrives and
// gathers in run order, so the outputs are the bytes of a single-process
// run. The other ranks compute the runs they are handed, with their own
// threads, and write nothing.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "geoloc/harness/montecarlo/run_distributor.h"
#include "geoloc/harness/montecarlo/run_journal.h"

namespace geoloc::distributed {

// What a rank other than 0 serves: how to compute run `run` of task `task`
// (a study's point), and how many runs at once (its threads; 1 for rendered
// runs, whose renderer uses the threads).
struct WorkerPlan {
  std::function<harness::RunRecord(int task, int run)> compute;
  int slots = 1;
};

class MpiJob {
 public:
  // MPI_Init_thread (MPI_THREAD_SERIALIZED: one thread at a time calls MPI).
  // Throws std::runtime_error when MPI cannot start.
  MpiJob();
  // Rank 0 tells every other rank to stop (each slot when it next asks
  // for work), then every rank calls MPI_Finalize.
  ~MpiJob();
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0: hands runs to the other ranks (RunMonteCarlo's distributor).
  harness::RunDistributor* coordinator();
  // Ranks > 0: `setup` (load the scenario, the image module...) and then
  // the runs rank 0 hands out, until it says stop; after `stop` is raised
  // (SIGTERM), the runs in flight are sent and no more are asked for. An
  // exception from `setup` or outside a run is reported to rank 0 (the
  // message, the runs held) and rethrown. Returns the runs it computed.
  long Serve(const std::function<WorkerPlan()>& setup, const std::atomic<bool>* stop);

  class Coordinator;

 private:
  int rank_ = 0;
  int size_ = 1;
  std::unique_ptr<Coordinator> coordinator_;
};

}  // namespace geoloc::distributed
