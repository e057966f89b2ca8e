// SIGINT (Ctrl-C), SIGTERM and SIGHUP (the terminal or ssh session closed) during `sandglass run`,
// `study` and `sweep`: the first asks the command to stop after its step; it then writes its checkpoint
// and every output up to that time and exits with exit_code_for_signal() (128 + the signal: 130 for
// Ctrl-C, 143 for SIGTERM, 129 for SIGHUP). A second signal ends the process at once with that code,
// leaving at most a `.tmp.<pid>` file, which the next command in that folder removes.
#pragma once

#include <atomic>

namespace sg::app {

class InterruptGuard {
 public:
  InterruptGuard();   // installs the handlers
  ~InterruptGuard();  // restores the ones before
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // Set by the first signal (Simulation::watch_stop_flag polls it).
  const std::atomic<bool>* flag() const;
  int signal() const;  // the first signal received, 0 if none
};

inline int exit_code_for_signal(int signal) { return 128 + signal; }

}  // namespace sg::app
