#include "mpi_protocol.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace geoloc::distributed::protocol {

void Check(int result, const char* what) {
  if (result == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(result, text, &length);
  throw std::runtime_error(std::string(what) + " failed: " + std::string(text, length));
}

int PollCapMicroseconds(double run_seconds) {
  const double us = run_seconds * 1e6 / 100.0;
  return static_cast<int>(
      std::clamp(us, double{kPollMinMicroseconds}, double{kPollMaxMicroseconds}));
}

void Backoff::Pause() {
  std::this_thread::sleep_for(std::chrono::microseconds(us_));
  waited_us_ += us_;
  const int cap = waited_us_ > 100L * cap_us_ ? kPollMaxMicroseconds : cap_us_;
  us_ = std::min(2 * us_, cap);
}

void Send(const std::string& text, int rank, int tag) {
  if (text.size() > static_cast<size_t>(kMaxMessageBytes)) {
    throw std::runtime_error("a message of " + std::to_string(text.size()) +
                             " bytes, over the limit of " + std::to_string(kMaxMessageBytes));
  }
  MPI_Request request;
  Check(MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD,
                  &request),
        "MPI_Isend");
  Backoff backoff;
  for (int done = 0;;) {
    Check(MPI_Test(&request, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return;
    backoff.Pause();
  }
}

bool TryReceive(int source, int tag, std::string* text, int* source_out, int* tag_out) {
  int found = 0;
  MPI_Status status;
  Check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &found, &status), "MPI_Iprobe");
  if (!found) return false;
  int count = 0;
  Check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
  if (count < 0 || count > kMaxMessageBytes) {
    throw std::runtime_error("rank " + std::to_string(status.MPI_SOURCE) + " sent a message of " +
                             std::to_string(count) + " bytes, over the limit of " +
                             std::to_string(kMaxMessageBytes));
  }
  text->assign(static_cast<size_t>(count), '\0');
  Check(MPI_Recv(text->data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  if (source_out) *source_out = status.MPI_SOURCE;
  if (tag_out) *tag_out = status.MPI_TAG;
  return true;
}

}  // namespace geoloc::distributed::protocol
