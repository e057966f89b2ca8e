#include "core/sim/hopper_accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/scene/hopper_builder.h"
#include "core/scene/time_step.h"
#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"
#include "core/version.h"
#include "core/stats/arch.h"

namespace sg {

Scene hopper_accuracy_scene(const Scene& base, const HopperAccuracySize& size, double dt_fraction, double skin,
                            int seed_offset) {
  if (!base.hopper) throw std::runtime_error("accuracy: " + base.source_path + " is not a hopper or silo scene");
  Scene s = base;
  if ((size.grains > 0 && size.grains != s.hopper->grain_count) || seed_offset > 0) {
    if (size.grains > 0) s.hopper->grain_count = size.grains;
    double top_z = 0;
    if (!refill_hopper(s, s.seed + static_cast<std::uint64_t>(std::max(seed_offset, 0)), top_z)) {
      std::ostringstream m;
      m << "--grains " << s.hopper->grain_count << ": the fill needs a rain column " << top_z << " m high, above the "
        << "hopper's height " << s.hopper->height << " m; give fewer grains";
      throw std::runtime_error(m.str());
    }
  }
  if (size.end_time > 0) s.end_time = size.end_time;
  if (size.settle_time >= 0) s.hopper->settle_time = size.settle_time;
  if (!(s.end_time > s.hopper->settle_time + s.steady_after)) {
    std::ostringstream m;
    m << "--hopper-time " << s.end_time << " s: the flow-rate window opens at settle time + flow.steady_after = "
      << s.hopper->settle_time + s.steady_after << " s; give a longer time (or a shorter --settle-time)";
    throw std::runtime_error(m.str());
  }
  set_dt_fraction(s, dt_fraction);
  s.neighbor_skin = skin;
  s.snapshot_every = 0;
  return s;
}

HopperAccuracyRun run_hopper_accuracy(const Scene& scene, const std::string& backend, const BackendOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  Simulation sim(scene, backend, opt);
  sim.run(scene.end_time, nullptr);
  sim.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const RunSummary sum = summarize_run(sim, wall, opt.threads, {});
  HopperAccuracyRun r;
  r.backend = sum.backend;
  r.made_by = sandglass_version();
  r.dt_over_rayleigh = sum.dt_over_rayleigh;
  r.skin = scene.neighbor_skin;
  r.rebuild_trigger = scene.rebuild_trigger;
  r.wall_seconds = wall;
  r.cpu_seconds = cpu;
  r.particle_steps_per_second = sum.particle_steps_per_second;
  r.steps = sum.steps;
  r.flow_rate = sum.flow_rate;
  r.arch_height = std::numeric_limits<double>::quiet_NaN();
  if (sim.fields() && scene.hopper) {
    const auto arches = find_arches(*sim.fields(), scene.statistics, 0.5 * scene.hopper->outlet_width, glm::length(scene.gravity));
    if (!arches.empty()) r.arch_height = arches[0].height;
  }
  return r;
}

namespace {

// Mean and sample standard deviation of the finite values (NaN where there are none / fewer than 2).
struct MeanSpread {
  double mean = std::numeric_limits<double>::quiet_NaN(), spread = std::numeric_limits<double>::quiet_NaN();
  int n = 0;
};
MeanSpread mean_spread(const std::vector<double>& values) {
  MeanSpread m;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++m.n;
  if (m.n == 0) return m;
  m.mean = sum / m.n;
  if (m.n < 2) return m;
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - m.mean) * (v - m.mean);
  m.spread = std::sqrt(ss / (m.n - 1));
  return m;
}

}  // namespace

HopperAccuracyRun combine_reference_runs(const std::vector<HopperAccuracyRun>& runs) {
  if (runs.empty()) throw std::invalid_argument("combine_reference_runs: no runs");
  if (runs.size() == 1) return runs.front();
  HopperAccuracyRun r = runs.front();
  r.seeds = static_cast<int>(runs.size());
  std::vector<double> rates, blocks, arches;
  double wall = 0, cpu = 0, steps = 0;
  for (const HopperAccuracyRun& x : runs) {
    wall += x.wall_seconds, cpu += x.cpu_seconds, steps += static_cast<double>(x.steps);
    rates.push_back(x.flow_rate.valid ? x.flow_rate.rate : std::numeric_limits<double>::quiet_NaN());
    if (x.flow_rate.valid) blocks.push_back(x.flow_rate.uncertainty);
    arches.push_back(x.arch_height);
  }
  r.wall_seconds = wall, r.cpu_seconds = cpu;
  r.steps = static_cast<std::uint64_t>(steps);
  // particle-steps/s of the whole set: the runs are the same size, so the mean rate weighted by time.
  r.particle_steps_per_second = 0;
  for (const HopperAccuracyRun& x : runs) r.particle_steps_per_second += x.particle_steps_per_second * x.wall_seconds;
  r.particle_steps_per_second /= wall > 0 ? wall : 1;
  const MeanSpread rate = mean_spread(rates), block = mean_spread(blocks), arch = mean_spread(arches);
  r.flow_rate.valid = rate.n > 0;
  r.flow_rate.rate = rate.mean;
  r.flow_rate_scatter = rate.spread;
  const double from_blocks = rate.n > 0 ? block.mean / std::sqrt(double(rate.n)) : 0;
  const double from_seeds = rate.n > 1 ? rate.spread / std::sqrt(double(rate.n)) : 0;
  r.flow_rate.uncertainty = std::max(from_blocks, from_seeds);
  r.arch_height = arch.mean;
  r.arch_height_scatter = arch.spread;
  return r;
}

std::vector<AccuracyRow> hopper_accuracy_rows(const HopperAccuracyRun& run, const HopperAccuracyRun& ref,
                                              const std::string& precision, bool is_reference) {
  AccuracyRow base;
  base.backend = run.backend;
  base.precision = precision;
  base.dt_over_rayleigh = run.dt_over_rayleigh;
  base.skin = run.skin;
  base.rebuild = rebuild_policy_name(run.rebuild_trigger);
  base.reference = is_reference;
  base.wall_seconds = run.wall_seconds;
  base.cpu_seconds = run.cpu_seconds;
  base.particle_steps_per_second = run.particle_steps_per_second;

  AccuracyRow flow = base;
  flow.case_name = "hopper_flow_rate";
  if (run.flow_rate.valid && ref.flow_rate.valid && ref.flow_rate.rate != 0) {
    flow.value = run.flow_rate.rate;
    flow.reference_value = ref.flow_rate.rate;
    flow.error = run.flow_rate.rate / ref.flow_rate.rate - 1.0;
    // Independent runs: their uncertainties add in quadrature. The reference row shows its own.
    const double one_run = std::isfinite(ref.flow_rate_scatter) ? std::max(run.flow_rate.uncertainty, ref.flow_rate_scatter)
                                                                 : run.flow_rate.uncertainty;
    const double u = is_reference ? run.flow_rate.uncertainty : std::hypot(one_run, ref.flow_rate.uncertainty);
    flow.uncertainty = u / std::abs(ref.flow_rate.rate);
  } else {
    flow.detail = "no flow rate: " + (run.flow_rate.valid ? ref.flow_rate.note : run.flow_rate.note);
  }

  AccuracyRow arch = base;
  arch.case_name = "hopper_arch_height";
  arch.value = run.arch_height;
  arch.reference_value = ref.arch_height;
  if (std::isfinite(run.arch_height) && std::isfinite(ref.arch_height) && ref.arch_height != 0) {
    arch.error = run.arch_height / ref.arch_height - 1.0;
    // Against a reference of n seeds: the mean's standard error, and one more trajectory's scatter.
    if (std::isfinite(ref.arch_height_scatter)) {
      const double of_mean = ref.arch_height_scatter / std::sqrt(double(ref.seeds));
      arch.uncertainty = (is_reference ? of_mean : std::hypot(ref.arch_height_scatter, of_mean)) / ref.arch_height;
    }
  } else {
    arch.detail = "no free-fall arch found (too few samples near the outlet)";
  }
  if (is_reference && run.seeds > 1) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "mean of %d seeds; 1 sigma between seeds %.3g kg/s", run.seeds, run.flow_rate_scatter);
    flow.detail = buf;
    std::snprintf(buf, sizeof buf, "mean of %d seeds; 1 sigma between seeds %.3g m", run.seeds, run.arch_height_scatter);
    arch.detail = buf;
  }
  return {flow, arch};
}

}  // namespace sg
