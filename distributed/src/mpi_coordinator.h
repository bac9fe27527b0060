#pragma once
// Rank 0's side (private to geoloc_distributed): hands runs out as the other
// ranks ask (mpi_protocol.h) and takes their records back.
#include <deque>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "geoloc/distributed/mpi_job.h"

namespace geoloc::distributed {

class MpiJob::Coordinator : public harness::RunDistributor {
 public:
  explicit Coordinator(int size) : size_(size) {}
  void Serve(int task, const harness::RunQueue& queue) override;
  // Tells every slot of every rank to stop, as each asks for work (the ones
  // waiting now, and those still starting up); returns when all have.
  void Finish();

 private:
  struct Slot {
    int rank = 0;
    int slot = 0;
    bool operator<(const Slot& o) const {
      return std::pair(rank, slot) < std::pair(o.rank, o.slot);
    }
  };
  struct Message {
    int rank = 0, tag = 0, slot = -1;
    bool more = false;
    std::string body;
  };
  bool Poll(Message* m);  // parses the header; throws DistributedError on nonsense
  void Quit(const Slot& s);
  // A rank that reported an error: it gets no more work; its waiting slots
  // are told to stop.
  std::string Fail(const Message& m, const std::map<Slot, int>& in_flight);

  int size_ = 1;
  std::deque<Slot> waiting_;          // slots that asked for work, oldest first
  std::map<int, int> slots_of_rank_;  // from each rank's first request
  std::map<int, int> slots_done_;     // slots told to stop or retired, by rank
  std::set<int> failed_ranks_;
  double mean_run_s_ = 0.0;  // of the runs other ranks returned, for the polls
  long runs_timed_ = 0;
};

}  // namespace geoloc::distributed
