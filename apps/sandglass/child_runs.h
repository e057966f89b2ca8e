// Runs of this same binary as child processes, a few at a time: what `sandglass ensemble` uses for
// its `sandglass run` of each seed. The children are started from /proc/self/exe (posix_spawn), so they
// are exactly the build that started them, wherever it lives and whatever PATH says.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sg::app {

struct ChildRun {
  std::string name;               // how messages name the run, e.g. "seed 5"
  std::vector<std::string> args;  // the arguments after argv[0], e.g. {"run", "--seed", "5", …}
  std::string log;                // its stdout and stderr (created or truncated, mode 644)
};

// Runs every one of `runs`, in order, at most `parallel` (≥ 1) at a time, and returns once all have
// exited with code 0. When one fails (a non-zero exit code or a signal), the others still running are
// stopped (SIGTERM) and waited for, and std::runtime_error says "the run of NAME failed (exit code C),
// see LOG" with the log's last line. SIGINT, SIGTERM or SIGHUP (those this process does not ignore)
// while runs are in flight stop them all the same way, then end this process by that signal.
void run_children(const std::vector<ChildRun>& runs, std::size_t parallel);

}  // namespace sg::app
