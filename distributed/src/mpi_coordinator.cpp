#include "mpi_coordinator.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mpi_protocol.h"

namespace geoloc::distributed {
namespace {

std::string RunList(const std::set<int>& runs) {
  std::string out;
  for (int r : runs) out += (out.empty() ? "" : ", ") + std::to_string(r);
  return out;
}

}  // namespace

bool MpiJob::Coordinator::Poll(Message* m) {
  if (!protocol::TryReceive(MPI_ANY_SOURCE, MPI_ANY_TAG, &m->body, &m->rank, &m->tag)) {
    return false;
  }
  const std::string who = "rank " + std::to_string(m->rank);
  const size_t nl = m->body.find('\n');
  std::istringstream header(m->body.substr(0, nl));
  m->slot = -1;
  m->more = false;
  int second = 0;
  bool ok = static_cast<bool>(header >> m->slot);
  if (m->tag == protocol::kTagRequest || m->tag == protocol::kTagResult) {
    ok = ok && static_cast<bool>(header >> second) && m->slot >= 0 && m->slot < protocol::kMaxSlots;
  } else if (m->tag != protocol::kTagError) {
    ok = false;
  }
  if (!ok || m->rank <= 0 || m->rank >= size_) {
    throw harness::DistributedError(who + " sent a message rank 0 cannot read (tag " +
                                    std::to_string(m->tag) + ")");
  }
  if (m->tag == protocol::kTagRequest) {
    if (second < 1 || second > protocol::kMaxSlots || m->slot >= second) {
      throw harness::DistributedError(who + " asked for work with " + std::to_string(second) +
                                      " slots");
    }
    slots_of_rank_[m->rank] = second;
  }
  m->more = m->tag == protocol::kTagResult && second != 0;
  m->body = nl == std::string::npos ? std::string() : m->body.substr(nl + 1);
  return true;
}

void MpiJob::Coordinator::Quit(const Slot& s) {
  protocol::Send("0 -1", s.rank, protocol::kTagWork + s.slot);
  ++slots_done_[s.rank];
}

std::string MpiJob::Coordinator::Fail(const Message& m, const std::map<Slot, int>& in_flight) {
  failed_ranks_.insert(m.rank);
  std::set<int> held;
  for (const auto& [s, run] : in_flight) {
    if (s.rank == m.rank && s.slot == m.slot) held.insert(run);
  }
  std::deque<Slot> keep;
  for (const Slot& s : waiting_) {
    if (s.rank == m.rank) {
      Quit(s);
    } else {
      keep.push_back(s);
    }
  }
  waiting_ = keep;
  return "rank " + std::to_string(m.rank) + " failed: " + m.body +
         (held.empty() ? std::string(" (it held no run)")
                       : "; it held run(s) " + RunList(held) + ", which are not journaled");
}

void MpiJob::Coordinator::Serve(int task, const harness::RunQueue& queue) {
  std::map<Slot, int> in_flight;                                 // the run each busy slot computes
  std::map<Slot, std::chrono::steady_clock::time_point> handed;  // when
  std::string failure;
  bool exhausted = false;
  protocol::Backoff backoff(protocol::PollCapMicroseconds(mean_run_s_));
  for (;;) {
    while (!exhausted && !waiting_.empty()) {
      const int run = queue.claim();
      if (run < 0) {
        exhausted = true;
        break;
      }
      const Slot s = waiting_.front();
      waiting_.pop_front();
      protocol::Send(std::to_string(task) + " " + std::to_string(run), s.rank,
                     protocol::kTagWork + s.slot);
      in_flight[s] = run;
      handed[s] = std::chrono::steady_clock::now();
    }
    if (!exhausted && queue.exhausted()) exhausted = true;
    if (exhausted && in_flight.empty()) break;
    Message m;
    if (!Poll(&m)) {
      backoff.Pause();
      continue;
    }
    backoff.Reset();
    const Slot s{m.rank, m.slot};
    if (m.tag == protocol::kTagRequest) {
      if (failed_ranks_.count(m.rank)) {
        Quit(s);
      } else {
        waiting_.push_back(s);
      }
    } else if (m.tag == protocol::kTagResult) {
      const auto it = in_flight.find(s);
      if (it == in_flight.end()) {
        throw harness::DistributedError("rank " + std::to_string(m.rank) + " slot " +
                                        std::to_string(m.slot) +
                                        " returned a run it was not handed");
      }
      harness::RunRecord record;
      try {
        record = harness::RunRecordFromJson(nlohmann::json::parse(m.body));
      } catch (const std::exception& e) {
        throw harness::DistributedError("rank " + std::to_string(m.rank) +
                                        " returned an unreadable record of run " +
                                        std::to_string(it->second) + ": " + e.what());
      }
      if (record.run_index != static_cast<std::uint64_t>(it->second)) {
        throw harness::DistributedError("rank " + std::to_string(m.rank) + " returned run " +
                                        std::to_string(record.run_index) + " for run " +
                                        std::to_string(it->second));
      }
      in_flight.erase(it);
      // The runs' mean duration (hand-out to record) sets how long polls wait.
      const double run_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - handed[s]).count();
      handed.erase(s);
      mean_run_s_ = (mean_run_s_ * runs_timed_ + run_s) / (runs_timed_ + 1);
      ++runs_timed_;
      backoff.SetCap(protocol::PollCapMicroseconds(mean_run_s_));
      queue.deliver(std::move(record));
      if (!m.more) {
        ++slots_done_[m.rank];  // stopping (SIGTERM): it asks for nothing more
      } else if (failed_ranks_.count(m.rank)) {
        Quit(s);
      } else {
        waiting_.push_back(s);
      }
    } else {  // kTagError
      const std::string text = Fail(m, in_flight);
      for (auto it = in_flight.begin(); it != in_flight.end();) {
        it = it->first.rank == m.rank && it->first.slot == m.slot ? in_flight.erase(it) : ++it;
      }
      if (failure.empty()) failure = text;
      queue.halt();  // no new run here either: the study stops and reports
      exhausted = true;
    }
  }
  if (!failure.empty()) throw harness::DistributedError(failure);
}

void MpiJob::Coordinator::Finish() {
  auto all_done = [&] {
    for (int r = 1; r < size_; ++r) {
      if (failed_ranks_.count(r)) continue;
      const auto known = slots_of_rank_.find(r);
      if (known == slots_of_rank_.end() || slots_done_[r] < known->second) return false;
    }
    return true;
  };
  protocol::Backoff backoff;
  for (;;) {
    while (!waiting_.empty()) {
      Quit(waiting_.front());
      waiting_.pop_front();
    }
    if (all_done()) return;
    Message m;
    if (!Poll(&m)) {
      backoff.Pause();
      continue;
    }
    backoff.Reset();
    if (m.tag == protocol::kTagRequest) {
      waiting_.push_back({m.rank, m.slot});
    } else if (m.tag == protocol::kTagResult) {
      // Only after a failure elsewhere: a run no study waits for any more.
      if (m.more) {
        waiting_.push_back({m.rank, m.slot});
      } else {
        ++slots_done_[m.rank];
      }
    } else {
      failed_ranks_.insert(m.rank);
    }
  }
}

}  // namespace geoloc::distributed
