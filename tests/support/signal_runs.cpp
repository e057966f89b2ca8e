#include "support/signal_runs.h"

#include "support/paths.h"

namespace sg::test {

CliResult run_and_signal(const std::string& args, const std::string& out, double delay, const std::string& signals) {
  std::string kill;
  for (std::size_t at = 0; at < signals.size();) {
    const std::size_t sp = signals.find(' ', at);
    kill += "kill " + signals.substr(at, sp - at) + " $pid 2>/dev/null; ";
    at = sp == std::string::npos ? signals.size() : sp + 1;
  }
  return run_shell(cli_path() + " " + args + " > " + out + ".log 2>&1 & pid=$!; for i in $(seq 1 2000); do [ -f " +
                   out + "/checkpoint.sgc ] && break; sleep 0.005; done; sleep " + std::to_string(delay) + "; " + kill +
                   "wait $pid; echo exit=$?; cat " + out + ".log");
}

}  // namespace sg::test
