#pragma once
// SIGINT and SIGTERM (Ctrl-C, a scheduler's time limit) ask a long command to
// stop cleanly: the flag is raised, the work in flight finishes and is
// journaled, and the command exits with kExitInterrupted saying how to
// resume. A second signal gets the default action (the handler resets
// itself), so a stuck command can still be killed at once.
#include <signal.h>

#include <atomic>

namespace geoloc::app {

inline std::atomic<bool>& InterruptFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

inline void OnInterrupt(int) { InterruptFlag().store(true); }

// Installs the handler; returns the flag it raises.
inline const std::atomic<bool>* InstallInterruptHandler() {
  static_assert(std::atomic<bool>::is_always_lock_free, "the flag is set in a signal handler");
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  return &InterruptFlag();
}

}  // namespace geoloc::app
