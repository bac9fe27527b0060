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
// Polls back off from kPollMinMicroseconds up to a cap while nothing comes:
// a hundredth of a run's duration (as measured), within kPollMinMicroseconds
// and kPollMaxMicroseconds. So the latency a run waits for its next one is
// about 1% of it (a 4 ms synthetic run, a 0.4 s rendered one), and a thread
// that waits long does not wake every 0.2 ms to take a loaded core's time
// from the runs (measured: docs/distributed.md).
inline constexpr int kPollMinMicroseconds = 50;
inline constexpr int kPollMaxMicroseconds = 5000;
// The cap for runs of `run_seconds` (0 = not measured yet: the minimum).
int PollCapMicroseconds(double run_seconds);

// Throws std::runtime_error naming `what` when an MPI call fails.
void Check(int mpi_result, const char* what);
// Sends `text` to `rank` with `tag`, polling until it is sent.
void Send(const std::string& text, int rank, int tag);
// The next message from `source` (MPI_ANY_SOURCE) with `tag` (MPI_ANY_TAG),
// if one is there; its source and tag in *source_out and *tag_out.
bool TryReceive(int source, int tag, std::string* text, int* source_out, int* tag_out);
// The wait between polls: doubles from the minimum to the cap, and starts
// again from the minimum after Reset() (something came). A wait that has
// lasted a hundred times the cap (rank 0 writing outputs, a sweep between
// points) goes on at the maximum.
class Backoff {
 public:
  explicit Backoff(int cap_us = kPollMaxMicroseconds) : cap_us_(cap_us) {}
  void Pause();
  void Reset() {
    us_ = kPollMinMicroseconds;
    waited_us_ = 0;
  }
  void SetCap(int cap_us) { cap_us_ = cap_us; }

 private:
  int us_ = kPollMinMicroseconds;
  int cap_us_;
  long waited_us_ = 0;
};

}  // namespace geoloc::distributed::protocol
