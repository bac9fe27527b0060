#pragma once
// Progress of a study (`geoloc sweep`, `geoloc budget`) on stderr: points
// done, runs done, runs per second and the time left. On a terminal one line
// redrawn in place (at most ten times a second); elsewhere (logs, CI) a line
// when a point finishes and at every tenth of the runs.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>

#include "geoloc/harness/study/sweep.h"

namespace geoloc::app {

class StudyProgress {
 public:
  StudyProgress() : tty_(::isatty(STDERR_FILENO) != 0) {}

  // Safe to call from several threads.
  void Update(const harness::StudyProgress& p) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const bool point_done = p.points_done != last_points_;
    const long long tenth = p.runs >= 10 ? p.runs / 10 : 1;
    const bool step = p.runs_done / tenth != last_runs_ / tenth;
    const double now = p.seconds;
    if (tty_ && !point_done && now - last_print_s_ < 0.1 && p.runs_done != p.runs) return;
    if (!tty_ && !point_done && !step) return;
    last_points_ = p.points_done;
    last_runs_ = p.runs_done;
    last_print_s_ = now;
    const double rate = p.seconds > 0.0 ? p.runs_computed / p.seconds : 0.0;
    char left[48] = "time left unknown";
    if (rate > 0.0) {
      std::snprintf(left, sizeof left, "about %.0f s left", (p.runs - p.runs_done) / rate);
    }
    std::fprintf(stderr, "%s  %d/%d points, %lld/%lld runs, %.1f runs/s, %.0f s, %s%s",
                 tty_ ? "\r" : "", p.points_done, p.points, p.runs_done, p.runs, rate, p.seconds,
                 left, tty_ ? "   " : "\n");
    if (tty_ && p.points_done == p.points) std::fprintf(stderr, "\n");
  }

 private:
  bool tty_;
  std::mutex mutex_;
  int last_points_ = -1;
  long long last_runs_ = -1;
  double last_print_s_ = -1.0;
};

// Progress of the one run report.html draws (a rendered point's run 0), on
// the same terms: frames done of the flight's, frames per second and the
// time left; on a terminal one line redrawn in place, elsewhere a line at
// every tenth of the frames.
class ReportRunProgress {
 public:
  ReportRunProgress(std::string who, int frames)
      : who_(std::move(who)),
        frames_(frames),
        tty_(::isatty(STDERR_FILENO) != 0),
        start_(std::chrono::steady_clock::now()) {}

  // One more frame observed (one thread).
  void Frame() {
    ++done_;
    const double now =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const int tenth = frames_ >= 10 ? frames_ / 10 : 1;
    const bool last = done_ == frames_;
    if (tty_ && !last && now - last_print_s_ < 0.1) return;
    if (!tty_ && !last && done_ / tenth == (done_ - 1) / tenth) return;
    last_print_s_ = now;
    const double rate = now > 0.0 ? done_ / now : 0.0;
    char left[48] = "time left unknown";
    if (rate > 0.0) std::snprintf(left, sizeof left, "about %.0f s left", (frames_ - done_) / rate);
    std::fprintf(stderr, "%s%s: report.html's run: %d/%d frames, %.1f frames/s, %.0f s, %s%s",
                 tty_ ? "\r" : "", who_.c_str(), done_, frames_, rate, now, left,
                 tty_ && !last ? "   " : "\n");
  }

 private:
  std::string who_;
  int frames_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  int done_ = 0;
  double last_print_s_ = -1.0;
};

}  // namespace geoloc::app
