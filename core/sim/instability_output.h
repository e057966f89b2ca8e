// What a run that stopped on a failed stability check leaves in its output folder:
//   particles_last_good.csv  the state at the last passing check (header as particles_final.csv)
//   instability.json         the violation (step, time, grain id, what, value, limit) and the last good step
#pragma once

#include <string>

#include "core/sim/health_monitor.h"
#include "core/sim/simulation.h"

namespace sg {

// Exit status of `sandglass run` (and sweep) when a run stopped on a failed stability check.
constexpr int kExitUnstable = 3;

// instability.json content: the failed check of replica `replica` of `sim` (its index and seed are
// named when the run has several).
std::string instability_json(const HealthReport& report, std::uint64_t last_good_step, double last_good_time,
                             const Simulation& sim, int replica);
std::string instability_json(const InstabilityError& e, const Simulation& sim);

// Writes both files into `dir` (which must exist), atomically; returns the last-good CSV's path.
std::string write_instability(const std::string& dir, Simulation& sim, const InstabilityError& e);
// The same for replica r, stopped alone in a run of several (sim.failure(r) must be set).
std::string write_replica_instability(const std::string& dir, Simulation& sim, int r);

}  // namespace sg
