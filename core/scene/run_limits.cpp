#include "core/scene/run_limits.h"

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace sg {

namespace {
std::string text(const char* f, double a, double b = 0, double c = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}
}  // namespace

double run_memory_bytes(double grains, std::size_t walls) {
  return grains * (17 * 8 + 3 * 4 + 3 * 8 + 1 + 24.0 * static_cast<double>(walls) + 8 + 14 * (4 + 4 + 24));
}

double available_memory_bytes() {
  double free = 0;
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") free = kib * 1024.0;
  // SANDGLASS_MEMORY_LIMIT=8G (K, M, G or bytes): as if the machine had no more (a shared machine, a
  // job's share, the fuzz targets).
  if (const char* env = std::getenv("SANDGLASS_MEMORY_LIMIT")) {
    char* end = nullptr;
    double limit = std::strtod(env, &end);
    if (end != env && limit > 0) {
      if (*end == 'K' || *end == 'k') limit *= 1024.0;
      else if (*end == 'M' || *end == 'm') limit *= 1024.0 * 1024.0;
      else if (*end == 'G' || *end == 'g') limit *= 1024.0 * 1024.0 * 1024.0;
      free = free > 0 ? std::min(free, limit) : limit;
    }
  }
  return free;
}

std::vector<std::string> run_size_problems(const Scene& s, const TimeStepReport& ts, double grains, double need) {
  std::vector<std::string> out;
  const std::string file = s.source_path + ": ";
  const double steps = s.end_time / ts.dt;
  if (!std::isfinite(steps) || steps > kMaxSteps)
    out.push_back(file + "time: " + text("end_time / dt = %.3g s / %.3g s = %.3g steps", s.end_time, ts.dt, steps) +
                  text(", more than %.0e: the run would not end; ", kMaxSteps) +
                  text("raise time.dt or time.dt_fraction (now %.3g T_R) or shorten time.end_time",
                       ts.dt_over_rayleigh));
  else if (steps < 1)
    out.push_back(file + "time: " +
                  text("end_time = %.3g s is shorter than one time step (dt = %.3g s): the run would take no step",
                       s.end_time, ts.dt));
  if (s.snapshot_every > 0) {
    const double snapshots = s.end_time / std::max(s.snapshot_every, ts.dt);
    if (snapshots > kMaxSnapshots)
      out.push_back(file + "output.snapshot_every: " +
                    text("%.3g s gives %.3g snapshots over %.3g s", s.snapshot_every, snapshots, s.end_time) +
                    text(" (about %.3g GB), more than %.0e: take a longer interval or 0 for none",
                         snapshots * grains * 200e-9, kMaxSnapshots));
    else if (s.snapshot_every < ts.dt)
      out.push_back(file + "output.snapshot_every: " +
                    text("%.3g s is shorter than a time step (dt = %.3g s): give at least dt", s.snapshot_every,
                         ts.dt));
  }
  const double free = available_memory_bytes();
  if (free > 0 && need > free)
    out.push_back(file + "grains: " + text("%.3g grains", grains) +
                  (s.replicas.count > 0 ? text(" in %.0f replicas", s.replicas.count) : std::string()) +
                  text(" need about %.3g GiB for the run, and this machine has %.3g GiB free: ", need / (1u << 30),
                       free / (1u << 30)) +
                  "lower grains.count (or the replicas), or run where there is more memory");
  return out;
}

}  // namespace sg
