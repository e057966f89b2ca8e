#include "core/backend/replica_layout.h"

#include <stdexcept>

#include "core/backend/pair_tables.h"
#include "core/backend/step_variant.h"
#include "core/neighbor/neighbor_build.h"

namespace sg {

void check_replicas_share_physics(const std::vector<Scene>& replicas, bool specialise, const std::string& backend) {
  if (replicas.empty()) throw std::invalid_argument(backend + " backend: no replica");
  const Scene& s0 = replicas[0];
  const StepVariant v0 = choose_step_variant(s0, specialise);
  const std::vector<PairMaterial<double>> pairs0 = grain_pair_table<double>(s0);
  for (std::size_t r = 1; r < replicas.size(); ++r) {
    const Scene& s = replicas[r];
    const StepVariant v = choose_step_variant(s, specialise);
    const std::vector<PairMaterial<double>> pairs = grain_pair_table<double>(s);
    bool same_pairs = pairs.size() == pairs0.size();
    for (std::size_t k = 0; same_pairs && k < pairs.size(); ++k)
      same_pairs = pairs[k].effective_youngs == pairs0[k].effective_youngs &&
                   pairs[k].effective_shear == pairs0[k].effective_shear &&
                   pairs[k].damping_beta == pairs0[k].damping_beta && pairs[k].friction == pairs0[k].friction;
    const bool same = s.dt == s0.dt && s.gravity == s0.gravity && s.normal_model == s0.normal_model && same_pairs &&
                      v.rotation == v0.rotation && v.friction == v0.friction && v.spin == v0.spin &&
                      v.planar == v0.planar;
    if (!same)
      throw std::invalid_argument(backend + " backend: replica " + std::to_string(r) +
                                  " differs from replica 0 in its time step, gravity, materials or physics switches; "
                                  "replicas may differ only in their grains and walls");
  }
}

ReductionChunks reduction_chunks(const std::vector<std::size_t>& first, int chunk) {
  if (first.empty() || chunk <= 0) throw std::invalid_argument("reduction_chunks: no segments or no chunk size");
  ReductionChunks c;
  const std::size_t segments = first.size() - 1;
  for (std::size_t s = 0; s < segments; ++s) {
    if (first[s + 1] < first[s]) throw std::invalid_argument("reduction_chunks: segments out of order");
    c.first_chunk.push_back(c.chunks());
    for (std::size_t b = first[s]; b < first[s + 1]; b += static_cast<std::size_t>(chunk)) {
      c.begin.push_back(static_cast<std::int32_t>(b));
      c.segment.push_back(static_cast<std::int32_t>(s));
    }
  }
  c.first_chunk.push_back(c.chunks());
  c.begin.push_back(static_cast<std::int32_t>(first.back()));
  return c;
}

int replica_cell_cap(const std::vector<std::size_t>& first) {
  long long cells = 0;
  for (std::size_t r = 0; r + 1 < first.size(); ++r) cells += max_grid_cells(static_cast<int>(first[r + 1] - first[r]));
  if (cells > 0x7fffffffLL) throw std::length_error("replica_cell_cap: more cells than an int numbers");
  return static_cast<int>(cells);
}

ReplicaRemoval plan_replica_removal(const std::vector<std::size_t>& first, const std::vector<char>& keep) {
  if (first.empty() || keep.size() != first.back())
    throw std::invalid_argument("remove_grains: one keep flag per grain");
  const std::size_t replicas = first.size() - 1;
  ReplicaRemoval plan;
  plan.first.push_back(0);
  for (std::size_t r = 0; r < replicas; ++r) {
    for (std::size_t i = first[r]; i < first[r + 1]; ++i)
      if (keep[i]) plan.kept.push_back(static_cast<std::int32_t>(i));
    plan.first.push_back(plan.kept.size());
    plan.lost.push_back(plan.first[r + 1] - plan.first[r] != first[r + 1] - first[r]);
    plan.shift.push_back(static_cast<std::int32_t>(plan.first[r]) - static_cast<std::int32_t>(first[r]));
  }
  return plan;
}

}  // namespace sg
