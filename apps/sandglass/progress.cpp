#include "apps/sandglass/progress.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace sg::app {

namespace {
std::string format_duration(double s) {
  s = s > 0 ? s : 0.0;  // the last report may land a hair past the end: never "-0s"
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) / 60) % 60);
  return buf;
}
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void ProgressPrinter::operator()(const Progress& p) {
  const double frac = p.end_time > 0 ? std::min(1.0, p.time / p.end_time) : 1.0;
  if (terminal_) {
    const int width = 24, filled = static_cast<int>(frac * width + 0.5);
    std::string bar(filled, '#');
    bar.append(width - filled, '-');
    std::fprintf(stderr, "\r[%s] %3.0f%%  t = %.3f / %.3f s  %8.0f steps/s  %lld in hopper  ETA %s   ", bar.c_str(),
                 100 * frac, p.time, p.end_time, p.steps_per_second, static_cast<long long>(p.grains_in_hopper),
                 format_duration(p.eta_seconds).c_str());
    std::fflush(stderr);
    drew_ = true;
    return;
  }
  // Plain lines: at most one every 10 s of wall time, plus the last.
  const double now = now_seconds();
  if (last_plain_ >= 0 && now - last_plain_ < 10.0 && frac < 1.0) return;
  last_plain_ = now;
  std::fprintf(stderr, "progress: t = %.3f / %.3f s (%.0f%%), %.0f steps/s, %lld grains in hopper, ETA %s\n", p.time,
               p.end_time, 100 * frac, p.steps_per_second, static_cast<long long>(p.grains_in_hopper),
               format_duration(p.eta_seconds).c_str());
}

void ProgressPrinter::finish() {
  if (drew_) std::fprintf(stderr, "\n");
  drew_ = false;
}

}  // namespace sg::app
