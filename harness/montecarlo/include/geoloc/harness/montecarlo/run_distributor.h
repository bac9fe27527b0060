#pragma once
// Where a Monte Carlo's runs go besides this process's own threads: other
// processes (the ranks of an MPI job, geoloc_distributed). RunMonteCarlo
// serves them from one thread while its own threads compute; both take run
// indices from the same queue, and every finished run comes back to
// RunMonteCarlo as its journal record (run_journal.h), so it is journaled and
// gathered exactly as a run of its own (docs/distributed.md). The harness
// knows only this interface: the single-process build has no distributor.
#include <functional>
#include <stdexcept>
#include <string>

#include "geoloc/harness/montecarlo/run_journal.h"

namespace geoloc::harness {

// A process of a distributed study failed (it threw, or its messages made no
// sense): the message names the rank and the runs it held. The finished runs
// are journaled; the study resumes with --resume.
class DistributedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The runs of one Monte Carlo, as the distributor sees them.
struct RunQueue {
  // The next run to compute, or -1 when none is left to hand out (all are
  // taken, or the study is stopping). Thread-safe: the local threads call it too.
  std::function<int()> claim;
  // True when claim() would hand out nothing more.
  std::function<bool()> exhausted;
  // A finished run from another process (called on the serving thread).
  std::function<void(RunRecord)> deliver;
  // Stops the local threads from claiming more (a remote process failed).
  std::function<void()> halt;
};

class RunDistributor {
 public:
  virtual ~RunDistributor() = default;
  // Hands the runs of `queue` to the other processes, as they ask, until
  // nothing is left to hand out and every run handed out has come back.
  // `task` names the Monte Carlo to them (a study's point index; 0 for
  // `geoloc montecarlo`). Throws DistributedError after the runs still in
  // flight on healthy processes came back, when a process failed.
  virtual void Serve(int task, const RunQueue& queue) = 0;
};

}  // namespace geoloc::harness
