// The hopper part of `sandglass accuracy`: one discharge of a hopper scene at a given dt / T_R and
// neighbour skin, its flow rate (with the block-slope uncertainty) and free-fall arch height, and the
// rows that compare it with a converged reference run.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"
#include "core/sim/accuracy_table.h"
#include "core/stats/flow_rate.h"

namespace sg {

// Size and length of the hopper runs, so that a sweep on a CPU stays short. 0 / negative: the scene's.
struct HopperAccuracySize {
  int grains = 0;           // grains poured in (the fill is rained again with the scene's seed)
  double end_time = 0;      // simulated time of each run, s (settling included)
  double settle_time = -1;  // s with the outlet closed
};

// The scene with `size` applied, dt = dt_fraction × T_R and the neighbour skin (largest diameters).
// seed_offset > 0 adds to the scene's seed and rains the fill again with it: another trajectory of the
// same configuration (the reference's seed-to-seed scatter). Throws std::runtime_error naming the flag
// when the grains do not fit or the run would end before the flow-rate window opens.
Scene hopper_accuracy_scene(const Scene& base, const HopperAccuracySize& size, double dt_fraction, double skin,
                            int seed_offset = 0);

struct HopperAccuracyRun {
  std::string backend;                  // the backend's name
  std::string made_by;                  // sandglass_version() of the build that ran it
  double dt_over_rayleigh = 0, skin = 0;
  double rebuild_trigger = 0.5;         // physics.rebuild_trigger, fraction of the skin
  double wall_seconds = 0;              // the whole run (fill, settling, discharge), s
  double cpu_seconds = 0;               // CPU time of the process over the run (all threads), s
  double particle_steps_per_second = 0;
  std::uint64_t steps = 0;
  FlowRateEstimate flow_rate;           // over the steady window
  double arch_height = 0;               // statistical free-fall arch above the outlet centre, m (NaN: none)
  // A reference made of several seeds (combine_reference_runs): how far one trajectory's flow rate
  // (kg/s) and arch height (m) scatter around the mean, 1σ between seeds. NaN for a single run.
  int seeds = 1;
  double flow_rate_scatter = std::numeric_limits<double>::quiet_NaN();
  double arch_height_scatter = std::numeric_limits<double>::quiet_NaN();
};

// Run the scene to its end_time without writing any file.
HopperAccuracyRun run_hopper_accuracy(const Scene& scene, const std::string& backend, const BackendOptions& opt);

// The reference of several runs of one configuration with different seeds (at least 2 for a scatter):
// the mean flow rate and arch height, their standard errors of the mean as the uncertainty (the flow
// rate's never below the mean block error / √N), the seed-to-seed standard deviations as the scatter,
// and the summed wall and CPU times. Runs without a flow rate or an arch are left out of that mean.
HopperAccuracyRun combine_reference_runs(const std::vector<HopperAccuracyRun>& runs);

// Two rows, "hopper_flow_rate" and "hopper_arch_height": the run's relative errors against `ref`.
// The flow rate's uncertainty combines the run's and the reference's: the run's is its block error, or
// the reference's seed-to-seed scatter where that is larger (one trajectory scatters like one seed).
// The arch height has an uncertainty only against a reference with a scatter. With `is_reference` the
// rows describe the reference itself (error 0, its own uncertainty).
std::vector<AccuracyRow> hopper_accuracy_rows(const HopperAccuracyRun& run, const HopperAccuracyRun& ref,
                                              const std::string& precision, bool is_reference);

}  // namespace sg
