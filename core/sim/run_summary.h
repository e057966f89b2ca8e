// What a run reports at its end (summary.json and the CLI's closing lines).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/simulation.h"
#include "core/stats/flow_rate.h"

namespace sg {

struct RunSummary {
  std::string scene, scene_file, backend;
  std::uint64_t seed = 0;  // the scene's random seed (fill jitter, size draws, recycler)
  int threads = 0;
  // A run whose thread count was tuned (core/sim/thread_tuner.h): the count at its end, the probe
  // slices and the switches; threads_final = 0 when it was not.
  int threads_final = 0, thread_probes = 0, thread_changes = 0;
  std::int64_t grains = 0, grains_final = 0;
  std::uint64_t steps = 0, neighbor_rebuilds = 0;
  double dt = 0, dt_over_rayleigh = 0, rayleigh_time = 0, contact_time = 0;
  double simulated_time = 0;             // s
  double wall_seconds = 0;               // whole run incl. output, s
  double step_seconds = 0;               // inside the backend, s
  double particle_steps_per_second = 0;  // Σ grains over steps / wall_seconds
  std::int64_t discharged_grains = 0;
  double discharged_mass = 0;    // kg
  double outlet_open_time = -1;  // s
  FlowRateEstimate flow_rate;    // over the steady window
  SteadyState steady;            // detected from the discharged mass (core/stats/flow_rate.h)
  // The arches of the time-averaged fields (free-fall, contact-number, velocity): height above the
  // outlet, m (NaN where none was found); empty without statistics.
  std::vector<std::pair<std::string, double>> arch_heights;
  std::vector<std::string> warnings;

  // One replica of a run of several (replica < 0: a run of the scene alone).
  int replica = -1, replicas = 1;
  double outlet_width = 0;  // m (0: no outlet)
  bool unstable = false;    // stopped by a failed stability check (its records end there)
  std::string instability;  // the failed check, described
  // Checkpoints: stopped early by SIGINT/SIGTERM (its records end at simulated_time), and the time of
  // the checkpoint this process continued from (−1: it ran from the start).
  bool interrupted = false;
  double resumed_from = -1;  // s
  std::string run_id;        // the run's identity (apps/sandglass/run_identity.h); "" for none
  // The run's files that could not be written (RunOutput::write_final), named in summary.json.
  std::vector<std::string> outputs_not_written;
};

// The steady window: from steady_after past the outlet opening to the end of the run, or, when grains
// are deleted, to the moment fewer than a quarter of them remain (the flow slows as the hopper empties).
// The fields are averaged over the same fixed window, so the flow rate keeps it; the detected steady
// state is reported beside it, with a warning when the fixed window starts before it, when none is
// found, or when its two halves disagree (drift).
// `replica`: which replica of `sim` (the counters of the whole run, steps and wall time, are shared).
RunSummary summarize_run(Simulation& sim, double wall_seconds, int threads, const std::vector<std::string>& warnings,
                         int replica = 0);

// summary.json content.
std::string summary_json(const RunSummary& s);

}  // namespace sg
