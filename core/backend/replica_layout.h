// Host-side bookkeeping of replicas that a backend holding several (make_backend with several scenes)
// shares: the check that the scenes can share one run, the chunks that the CUDA backend's per-replica
// reductions sum in a fixed order, the cell cap of one grid per replica, and what a removal does to
// the replicas' slices. Plain C++, so that it is tested without a GPU.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace sg {

// Throws std::invalid_argument("<backend> backend: replica r differs from replica 0 …") for the first
// scene whose time step, gravity, normal force model, grain pair properties or step variant
// (step_variant.h, with `specialise`) is not replica 0's: replicas may differ only in their grains and
// walls.
void check_replicas_share_physics(const std::vector<Scene>& replicas, bool specialise, const std::string& backend);

// Segments of consecutive grains (replica r: [first[r], first[r + 1])), cut into chunks of at most
// `chunk` grains that never straddle two segments. A reduction sums each chunk in a fixed order and
// then each segment's chunks in order, so that a segment's sums have the bits of the same reduction
// over that segment alone (chunk c of a lone segment is grains [c · chunk, (c + 1) · chunk)).
// Empty segments have no chunks.
struct ReductionChunks {
  std::vector<std::int32_t> begin;        // first grain of each chunk; begin[chunks] = the grain count  (chunks + 1)
  std::vector<std::int32_t> segment;      // segment of each chunk                                     (chunks)
  std::vector<std::int32_t> first_chunk;  // first chunk of each segment; first_chunk[segments] = chunks (segments + 1)
  int chunks() const { return static_cast<int>(segment.size()); }
};
ReductionChunks reduction_chunks(const std::vector<std::size_t>& first, int chunk);

// The cells that one grid per replica may have in all: Σ max_grid_cells(count of replica r)
// (max_grid_cells(n) for one replica), the size of the cell arrays and the range of the sort keys.
int replica_cell_cap(const std::vector<std::size_t>& first);

// What removing the grains whose keep flag is 0 does to replicas [first[r], first[r + 1]): the kept
// grains in order (old indices), the new first grain of each replica, which replicas lost grains
// (they rebuild their lists) and by how much the others' indices moved (their lists are kept, their
// partner indices shifted).
struct ReplicaRemoval {
  std::vector<std::int32_t> kept;   // old index of each kept grain, increasing  (kept count)
  std::vector<std::size_t> first;   // new first grain of each replica            (replicas + 1)
  std::vector<char> lost;           // 1: the replica lost grains                 (replicas)
  std::vector<std::int32_t> shift;  // new first − old first                      (replicas)
};
ReplicaRemoval plan_replica_removal(const std::vector<std::size_t>& first, const std::vector<char>& keep);

}  // namespace sg
