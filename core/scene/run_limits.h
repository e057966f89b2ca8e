// How big a run is before it starts: memory, steps and files, against sane limits and the machine's
// free memory, so that a scene that would exhaust memory, never end or flood the disk is refused with
// the estimate in the message instead of being accepted and failing late (or never).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/time_step.h"

namespace sg {

// Above these a run is refused (docs/scenes.md, "Limits").
constexpr double kMaxSteps = 1e11;             // ~ a day at 10^6 steps/s
constexpr double kMaxSnapshots = 1e5;          // VTK snapshots of one run
constexpr double kMaxFillSitesPerLayer = 1e7;  // lattice sites of one layer of a hopper fill

// Memory of the CPU backend for `grains` grains and `walls` walls: the state, reference positions,
// wall springs and a dense packing's ~14 neighbours per grain (partner, id, spring), bytes. What each
// replica takes besides is in core/sim/run_checks.h.
double run_memory_bytes(double grains, std::size_t walls);

// MemAvailable of /proc/meminfo, or SANDGLASS_MEMORY_LIMIT (bytes, or with K, M or G) when that is
// lower, bytes (0 when neither can be read: no check is made then).
double available_memory_bytes();

// What makes the run of `s` (with `replica_grains` grains in all, every replica counted, needing
// `memory_bytes` of memory) unbounded: one message per problem, naming the keys to change and giving
// the estimate; empty when none. core/sim/run_checks.h makes these checks with the estimates.
std::vector<std::string> run_size_problems(const Scene& s, const TimeStepReport& ts, double replica_grains,
                                           double memory_bytes);

}  // namespace sg
