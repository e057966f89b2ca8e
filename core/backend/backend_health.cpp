// The default stability check and checkpoint of Backend, from the host view (core/backend/backend.h).
#include <omp.h>

#include "core/backend/backend.h"

namespace sg {

HealthReport Backend::check_health(const HealthLimits& limits) {
  const ParticleView v = host_view();
  // The single-grain and wall checks first: a state with NaN or far-flung grains is not put on a grid.
  const HealthReport alone = scan_health(v, NeighborList{}, limits, omp_get_max_threads());
  if (!alone.ok()) return alone;
  // A neighbour list without skin lists exactly the overlapping pairs.
  const ParticleState s = copy_of(v);
  NeighborList list;
  CellGrid grid;
  rebuild_neighbor_list(s, 0.0, std::vector<std::uint8_t>(s.size(), 0), list, grid, omp_get_max_threads());
  return scan_health(v, list, limits, omp_get_max_threads());
}

void Backend::keep_checkpoint() { checkpoint_ = copy_of(host_view()); }

ParticleView Backend::checkpoint_view() { return make_host_view(checkpoint_); }

}  // namespace sg
