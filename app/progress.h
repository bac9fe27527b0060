#pragma once
// Progress of a long command on stderr: a bar redrawn in place on a
// terminal; elsewhere (logs, CI) a plain line every 10 %. Both with the
// elapsed time and, once something is done, an estimate of what is left.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

namespace geoloc::app {

class Progress {
 public:
  // `unit`: what is counted ("frames", "runs").
  Progress(int total, std::string unit)
      : total_(total),
        unit_(std::move(unit)),
        tty_(::isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}

  // `done` of total finished; safe to call from several threads.
  void Update(int done) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double left = done > 0 ? elapsed * (total_ - done) / done : 0.0;
    if (tty_) {
      const int width = 40, filled = total_ > 0 ? width * done / total_ : width;
      std::fprintf(stderr, "\r  [%s%s] %d/%d %s, %.0f s, about %.0f s left ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                   total_, unit_.c_str(), elapsed, left);
      if (done == total_) std::fprintf(stderr, "\n");
    } else if (done == total_ || (total_ >= 10 && done % (total_ / 10) == 0)) {
      std::fprintf(stderr, "  %d/%d %s, %.0f s, about %.0f s left\n", done, total_, unit_.c_str(),
                   elapsed, left);
    }
  }

 private:
  int total_;
  std::string unit_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace geoloc::app
