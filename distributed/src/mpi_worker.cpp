// The ranks other than 0: compute the runs rank 0 hands out (mpi_protocol.h).
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "geoloc/distributed/mpi_job.h"
#include "mpi_protocol.h"

namespace geoloc::distributed {
namespace {

// One rank's slots take turns calling MPI (MPI_THREAD_SERIALIZED).
class Link {
 public:
  void Send(const std::string& text, int tag) {
    const std::lock_guard<std::mutex> lock(mutex_);
    protocol::Send(text, 0, tag);
  }
  bool TryReceive(int tag, std::string* text) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return protocol::TryReceive(0, tag, text, nullptr, nullptr);
  }

 private:
  std::mutex mutex_;
};

}  // namespace

long MpiJob::Serve(const std::function<WorkerPlan()>& setup, const std::atomic<bool>* stop) {
  if (rank_ == 0) throw std::logic_error("MpiJob::Serve on rank 0");
  Link link;
  WorkerPlan plan;
  try {
    plan = setup();
    if (plan.slots < 1 || plan.slots > protocol::kMaxSlots) {
      throw std::runtime_error("a rank serves 1 to " + std::to_string(protocol::kMaxSlots) +
                               " runs at once (got " + std::to_string(plan.slots) + ")");
    }
  } catch (const std::exception& e) {
    link.Send("-1\n" + std::string(e.what()), protocol::kTagError);
    throw;
  }
  std::atomic<bool> failing{false};
  std::atomic<long> computed{0};
  std::mutex error_mutex;
  std::string error;
  auto stopping = [&] { return failing.load() || (stop && stop->load()); };
  auto slot_loop = [&](int slot) {
    double last_run_s = 0.0;  // sets how long the polls for the next run wait
    try {
      link.Send(std::to_string(slot) + " " + std::to_string(plan.slots), protocol::kTagRequest);
      for (;;) {
        std::string work;
        protocol::Backoff backoff(protocol::PollCapMicroseconds(last_run_s));
        while (!link.TryReceive(protocol::kTagWork + slot, &work)) {
          if (failing) return;  // another slot failed: the rank is going
          backoff.Pause();
        }
        std::istringstream in(work);
        int task = 0, run = -1;
        if (!(in >> task >> run)) throw std::runtime_error("rank 0 sent unreadable work");
        if (run < 0) return;  // stop
        const auto t0 = std::chrono::steady_clock::now();
        const harness::RunRecord record = plan.compute(task, run);
        last_run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++computed;
        const bool more = !stopping();
        link.Send(std::to_string(slot) + (more ? " 1\n" : " 0\n") +
                      harness::ToJson(record).dump(-1, ' ', false,
                                                   nlohmann::json::error_handler_t::replace),
                  protocol::kTagResult);
        if (!more) return;
      }
    } catch (const std::exception& e) {
      failing = true;
      {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = e.what();
      }
      try {
        link.Send(std::to_string(slot) + "\n" + e.what(), protocol::kTagError);
      } catch (const std::exception&) {
        // MPI itself failed: the job ends anyway.
      }
    }
  };
  std::vector<std::thread> threads;
  for (int s = 1; s < plan.slots; ++s) threads.emplace_back(slot_loop, s);
  slot_loop(0);
  for (auto& t : threads) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  return computed;
}

}  // namespace geoloc::distributed
