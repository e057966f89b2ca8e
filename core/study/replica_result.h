// What a study needs from one (outlet, seed) replica once its run is over, in a form that can cross a
// process boundary: a study split over MPI ranks (apps/sandglass/study_ranks.h) runs each rank's share
// of the replicas, and every rank sends its ReplicaResults, packed into bytes, to rank 0, which
// summarises all of them as one process would. Doubles travel as their bytes, so rank 0 sees the same
// bits the running rank had, and the study's files do not depend on how the replicas were split.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/run_summary.h"
#include "core/stats/fields.h"

namespace sg {

struct ReplicaResult {
  RunSummary summary;
  std::unique_ptr<FieldAccumulator> fields;  // null: the run has no statistics
  std::int64_t grains_in_hopper = 0;         // at the end of the run
};

// The replica's bytes; `pack_replica_results` concatenates several.
std::string pack_replica_results(const std::vector<ReplicaResult>& results);
// The inverse: `scenes[i]` is the scene of the i-th packed result (its fields' grid, gravity and ε come
// from it, as the Simulation made them). Throws std::runtime_error when the bytes are cut short, hold
// more or fewer results than `scenes`, or their fields do not fit the scene's grid.
std::vector<ReplicaResult> unpack_replica_results(const std::string& bytes, const std::vector<Scene>& scenes);

// Contiguous shares of `weights.size()` items over `parts` parts, balanced by weight (a replica's
// grain count: every replica runs the same steps). Returns parts + 1 offsets: part p takes items
// [offsets[p], offsets[p + 1]); a part may be empty when there are more parts than items.
std::vector<std::size_t> split_by_weight(const std::vector<std::int64_t>& weights, int parts);

}  // namespace sg
