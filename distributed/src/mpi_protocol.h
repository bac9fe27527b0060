#pragma once
// The messages between rank 0 and the other ranks (private to
// geoloc_distributed). A rank serves in "slots", one per run it computes
// at a time; every message names its slot.
//   worker -> 0, kTagRequest: "SLOT SLOTS": this slot wants a run.
//   worker -> 0, kTagResult:  "SLOT MORE\n" + the run's journal record (JSON):
//                             a finished run; MORE 1 asks for the next one.
//   worker -> 0, kTagError:   "SLOT\n" + message: the rank stops (SLOT -1:
//                             before it served); the slot's run is lost.
//   0 -> worker, kTagWork + SLOT: "TASK RUN": compute it; RUN -1: stop.
// Waiting polls (MPI_Iprobe, then a sleep that backs off) rather than blocking in
// MPI: a blocked OpenMPI receive spins on a core the runs need.
#include <mpi.h>

#include <string>

namespace geoloc::distributed::protocol {

inline constexpr int kTagRequest = 1;
inline constexpr int kTagResult = 2;
inline constexpr int kTagError = 3;
inline constexpr int kTagWork = 16;  // + slot
inline constexpr int kMaxSlots = 1024;
// A message longer than this is refused (a run's record is a few kB).
inline constexpr int kMaxMessageBytes = 64 << 20;
// Polls back off from kPollMinMicroseconds to kPollMaxMicroseconds while
// nothing comes: a rendered run takes ~0.4 s, so 5 ms of latency costs ~1%,
// and a thread that wakes every 0.2 ms takes a loaded core's time from the
// runs (measured: docs/distributed.md).
inline constexpr int kPollMinMicroseconds = 50;
inline constexpr int kPollMaxMicroseconds = 5000;

// Throws std::runtime_error naming `what` when an MPI call fails.
void Check(int mpi_result, const char* what);
// Sends `text` to `rank` with `tag`, polling until it is sent.
void Send(const std::string& text, int rank, int tag);
// The next message from `source` (MPI_ANY_SOURCE) with `tag` (MPI_ANY_TAG),
// if one is there; its source and tag in *source_out and *tag_out.
bool TryReceive(int source, int tag, std::string* text, int* source_out, int* tag_out);
// The wait between polls: doubles from the minimum to the maximum, and
// starts again from the minimum after Reset() (something came).
class Backoff {
 public:
  void Pause();
  void Reset() { us_ = kPollMinMicroseconds; }

 private:
  int us_ = kPollMinMicroseconds;
};

}  // namespace geoloc::distributed::protocol
