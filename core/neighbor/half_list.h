// The CPU backend's Verlet list: each pair once (a half list), in the row of the grain that owns it,
// with the grains grouped in slabs — the cell grid's layers across one axis (slab_axis) — so that the
// force loop can write both grains of a pair without races and in an order that no thread count
// changes (cpu_forces.cpp):
//  * the owner of a pair is the grain of the lower slab, or of the lower index in one slab, so a row
//    of slab s lists partners of slab s or s + 1 only (a layer is at least one cut-off thick);
//  * the slabs of even index are done first, each by one thread in grain order, then the odd ones: two
//    slabs done at once are two apart, so they write disjoint grains, and every grain receives its
//    contributions in one fixed order.
// The CUDA backend keeps the full list (one thread per grain, no writes to a partner).
#pragma once

#include <cstdint>
#include <vector>

#include "core/neighbor/neighbor_list.h"

namespace sg {

// The slabs of a half list: slab s holds grains[start[s] … start[s + 1]), in ascending index.
// Grain i's place in `grains` is its row of the half list (NeighborList::row_of): the rows, and the force
// loop's sums, are stored in slab order, so that the slabs done at once write apart in memory, not into
// the same cache lines.
struct GrainSlabs {
  std::vector<std::int32_t> start;   // (slabs + 1)
  std::vector<std::int32_t> grains;  // (n)
  int count() const { return start.empty() ? 0 : static_cast<int>(start.size()) - 1; }
};

// The axis across which the slabs are cut: the grid's longest, unless another at least half as long
// has the grains more in its order — consecutive grains in different layers at most half as often as
// for grains in no order (a filled bed numbered layer by layer). Then a run of slabs is a run of grain
// indices, and the threads that keep runs of slabs (cpu_backend.h) write apart in the grains' arrays,
// not into the same cache lines. It depends on the grains alone, never on the thread count.
int slab_axis(const GrainArrays<double>& g, const GridGeometry& geo);

// Rebuilds `list` as the half list of the grains `g` points at (read: x, y, z, radius, id, reset) and
// `slabs` with it. A pair's tangential spring is carried over from `list` (the previous half list of
// the same grains in the same order) from whichever of its grains owned it, turned to the new owner's
// side, unless either grain is flagged in g.reset.
void rebuild_half_list(const GrainArrays<double>& g, double skin, NeighborList& list, GrainSlabs& slabs, CellGrid& grid,
                       int threads);

}  // namespace sg
