// The hopper part of `sandglass accuracy`: one discharge of a hopper scene at a given dt / T_R and
// neighbour skin, its flow rate (with the block-slope uncertainty) and free-fall arch height, and the
// rows that compare it with a converged reference run.
#pragma once

#include <cstdint>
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
// Throws std::runtime_error naming the flag when the grains do not fit or the run would end before
// the flow-rate window opens.
Scene hopper_accuracy_scene(const Scene& base, const HopperAccuracySize& size, double dt_fraction, double skin);

struct HopperAccuracyRun {
  std::string backend;                  // the backend's name
  double dt_over_rayleigh = 0, skin = 0;
  double wall_seconds = 0;              // the whole run (fill, settling, discharge), s
  double cpu_seconds = 0;               // CPU time of the process over the run (all threads), s
  double particle_steps_per_second = 0;
  std::uint64_t steps = 0;
  FlowRateEstimate flow_rate;           // over the steady window
  double arch_height = 0;               // statistical free-fall arch above the outlet centre, m (NaN: none)
};

// Run the scene to its end_time without writing any file.
HopperAccuracyRun run_hopper_accuracy(const Scene& scene, const std::string& backend, const BackendOptions& opt);

// Two rows, "hopper_flow_rate" and "hopper_arch_height": the run's relative errors against `ref`.
// The flow rate's uncertainty combines both runs' block errors; the arch height has no statistical
// estimate (NaN). With `is_reference` the rows describe the reference run itself (error 0).
std::vector<AccuracyRow> hopper_accuracy_rows(const HopperAccuracyRun& run, const HopperAccuracyRun& ref,
                                              const std::string& precision, bool is_reference);

}  // namespace sg
