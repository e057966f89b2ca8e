// The default stability check and checkpoint of Backend, from the host view (core/backend/backend.h).
#include <omp.h>

#include <stdexcept>
#include <string>

#include "core/backend/backend.h"

namespace sg {

namespace {
// The default check of host view `v`: the single-grain and wall checks first (a state with NaN or
// far-flung grains is not put on a grid), then every pair with a list without skin, which lists
// exactly the overlapping pairs.
HealthReport scan_view(const ParticleView& v, const HealthLimits& limits) {
  const HealthReport alone = scan_health(v, NeighborList{}, limits, omp_get_max_threads());
  if (!alone.ok()) return alone;
  const ParticleState s = copy_of(v);
  NeighborList list;
  CellGrid grid;
  rebuild_neighbor_list(s, 0.0, std::vector<std::uint8_t>(s.size(), 0), list, grid, omp_get_max_threads());
  return scan_health(v, list, limits, omp_get_max_threads());
}
}  // namespace

HealthReport Backend::check_health(const HealthLimits& limits) { return scan_view(host_view(), limits); }

std::vector<HealthReport> Backend::check_replica_health(const std::vector<HealthLimits>& limits,
                                                        const std::vector<char>& active) {
  const int replicas = replica_count();
  if (static_cast<int>(limits.size()) != replicas || static_cast<int>(active.size()) != replicas)
    throw std::invalid_argument("check_replica_health: limits and an active flag per replica");
  if (replicas == 1) return {active[0] ? check_health(limits[0]) : HealthReport{}};
  const ParticleView all = host_view();
  std::vector<HealthReport> out(replicas);
  for (int r = 0; r < replicas; ++r)
    if (active[r])
      out[r] = scan_view(slice_of(all, replica_first(r), replica_first(r + 1) - replica_first(r)), limits[r]);
  return out;
}

void Backend::keep_checkpoint() { checkpoint_ = copy_of(host_view()); }

ParticleView Backend::checkpoint_view() { return make_host_view(checkpoint_); }

void Backend::save_state(ByteWriter&) {
  throw std::runtime_error("the " + name() + " backend does not write checkpoints");
}

void Backend::restore_state(ByteReader&, bool) {
  throw std::runtime_error("the " + name() + " backend cannot continue from a checkpoint");
}

}  // namespace sg
