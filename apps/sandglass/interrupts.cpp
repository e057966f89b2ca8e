#include "apps/sandglass/interrupts.h"

#include <unistd.h>

#include <csignal>
#include <cstring>

namespace sg::app {

namespace {
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
struct sigaction g_old_int, g_old_term, g_old_hup;

// Only async-signal-safe calls: an atomic store, write(2) and _exit(2).
void on_signal(int sig) {
  if (g_signal != 0) {
    constexpr char kNow[] = "\nsandglass: second interrupt: exiting now, without a checkpoint\n";
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kNow, sizeof kNow - 1);
    _exit(128 + g_signal);
  }
  g_signal = sig;
  g_stop.store(true);
  constexpr char kMsg[] =
      "\nsandglass: interrupted: finishing the step, then writing the checkpoint and outputs (again to exit now)\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kMsg, sizeof kMsg - 1);
}
}  // namespace

InterruptGuard::InterruptGuard() {
  g_stop.store(false);
  g_signal = 0;
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
  sigaction(SIGHUP, &sa, &g_old_hup);  // the terminal or the ssh session closed: as SIGTERM
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  sigaction(SIGHUP, &g_old_hup, nullptr);
}

const std::atomic<bool>* InterruptGuard::flag() const { return &g_stop; }
int InterruptGuard::signal() const { return g_signal; }

}  // namespace sg::app
