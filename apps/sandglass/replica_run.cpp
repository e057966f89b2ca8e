#include "apps/sandglass/replica_run.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "apps/sandglass/interrupts.h"
#include "apps/sandglass/progress.h"
#include "core/scene/replicas.h"
#include "core/sim/instability_output.h"
#include "core/sim/replica_output.h"
#include "core/sim/simulation.h"

namespace sg::app {

namespace {
// "a, b, c" of at most `most` values, then "…".
template <class T, class F>
std::string listed(const std::vector<T>& v, F&& text, std::size_t most = 8) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < most; ++i) s += (i ? ", " : "") + text(v[i]);
  if (v.size() > most) s += ", …";
  return s;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
}  // namespace

int run_replicas(const RunStart& rs, const BackendOptions& opt) {
  const RunArgs& a = rs.args;
  const LoadedScene& ls = rs.loaded;
  const std::string& out = rs.out;
  const std::vector<Scene> scenes = replica_scenes(ls.scene);
  Simulation sim(scenes, a.backend, opt);
  print_scene_header(sim.scene(), sim.time_step());
  std::vector<std::uint64_t> seeds;
  std::vector<double> outlets;
  std::vector<std::size_t> grains;
  std::size_t total = 0;
  for (const Scene& s : scenes) {
    seeds.push_back(s.seed), outlets.push_back(s.hopper->outlet_width), grains.push_back(s.grains.size());
    total += s.grains.size();
  }
  std::printf("replicas     %d (%zu grains in all): seeds %s; outlets %s m; grains %s\n", sim.replica_count(), total,
              listed(seeds, [](std::uint64_t v) { return std::to_string(v); }).c_str(),
              listed(outlets, [](double v) { return fmt("%.4g", v); }).c_str(),
              listed(grains, [](std::size_t v) { return std::to_string(v); }).c_str());
  std::printf("backend      %s, %d threads\noutput       %s/replica_NNN/, replicas.csv, summary.json\n",
              sim.backend().name().c_str(), opt.threads, out.c_str());
  std::fflush(stdout);

  if (!rs.resume) start_from_checkpoint(rs, sim, {});  // --from: before the first snapshots
  ReplicaRunOutput output(out, sim, a.snapshots, rs.resume);
  if (rs.resume) start_from_checkpoint(rs, sim, output.outputs());
  const std::vector<RunOutput*> each = output.outputs();
  RunCheckpoints checkpoints(rs, sim, std::vector<const RunOutput*>(each.begin(), each.end()));
  const std::uint64_t first_step = sim.steps();  // a resumed or continued run starts past 0
  print_start(rs, sim, checkpoints);
  std::fflush(stdout);
  const InterruptGuard interrupts;
  sim.watch_stop_flag(interrupts.flag());
  ProgressPrinter printer(stderr_is_terminal());
  sim.run(
      sim.scene().end_time,
      [&printer, &checkpoints](const Progress& p) {
        printer(p);
        checkpoints.poll();
      },
      0.5, [&checkpoints] { return checkpoints.at_slice_end(); });
  printer.finish();
  if (interrupts.signal()) checkpoints.write(true), sim.finish();
  else checkpoints.write_final();

  const double wall = checkpoints.wall_seconds();
  std::vector<RunSummary> summaries;
  for (int r = 0; r < sim.replica_count(); ++r) {
    summaries.push_back(summarize_run(sim, wall, opt.threads, ls.warnings, r));
    summaries.back().interrupted = interrupts.signal() != 0;
    if (rs.resume) summaries.back().resumed_from = rs.checkpoint->recipe.time;
    summaries.back().run_id = rs.run_id;
  }
  output.write_final(summaries);
  const RunSummary& run = summaries[0];
  std::printf("done         %s in %.2f s wall (%.3g particle-steps/s over all replicas), %llu neighbour "
              "rebuilds\n",
              steps_run(first_step, run.steps).c_str(), run.wall_seconds, run.particle_steps_per_second,
              static_cast<unsigned long long>(run.neighbor_rebuilds));
  int unstable = 0;
  for (const RunSummary& s : summaries) {
    if (s.unstable) {
      ++unstable;
      std::fprintf(stderr, "error: replica %d (seed %llu) stopped, unstable: %s; its last good state is in %s/%s/\n",
                   s.replica, static_cast<unsigned long long>(s.seed), s.instability.c_str(), out.c_str(),
                   replica_dir_name(s.replica).c_str());
      continue;
    }
    if (s.flow_rate.valid)
      std::printf("replica %3d  seed %llu, D0 %.4g m: %.5g ± %.2g kg/s%s\n", s.replica,
                  static_cast<unsigned long long>(s.seed), s.outlet_width, s.flow_rate.rate, s.flow_rate.uncertainty,
                  s.steady.found ? "" : " (no steady state detected)");
    else
      std::printf("replica %3d  seed %llu: flow rate not measured: %s\n", s.replica,
                  static_cast<unsigned long long>(s.seed), s.flow_rate.note.c_str());
  }
  if (sim.health(0).enabled())
    std::printf("stability    %llu checks; %d of %d replicas stopped; %.3g s in checks = %.2f %% of the step time\n",
                static_cast<unsigned long long>(sim.health(0).checks()), unstable, sim.replica_count(),
                sim.health_seconds(), 100.0 * sim.health_seconds() / std::max(1e-12, sim.step_seconds()));
  std::printf("wrote        %s/{summary.json, replicas.csv, replica_NNN/}\n", out.c_str());
  if (interrupts.signal()) {
    std::fprintf(stderr,
                 "interrupted  at t = %.6g s of %.6g: checkpoint %s; the outputs up to then are in %s\n"
                 "             continue with: sandglass run --resume %s\n",
                 run.simulated_time, sim.scene().end_time, checkpoints.path().c_str(), out.c_str(), out.c_str());
    return exit_code_for_signal(interrupts.signal());
  }
  return unstable ? kExitUnstable : 0;
}

}  // namespace sg::app
