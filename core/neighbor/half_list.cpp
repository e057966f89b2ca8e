#include "core/neighbor/half_list.h"

#include <algorithm>
#include <utility>

namespace sg {

namespace {

// The spring of pair (i, j) from i's side in the previous half list: in i's row (i owned it) or in
// j's row with the sign turned (j owned it); 0 when neither listed it.
Vec3<double> carried_half_spring(NeighborList& old, bool have_old, const GrainArrays<double>& g, int i, int j) {
  if (!have_old || g.reset[i] || g.reset[j]) return Vec3<double>{0, 0, 0};
  const NeighborRow<double> row_i = old.row(i);
  for (int k = 0; k < row_i.count; ++k)
    if (row_i.partner_id[k] == g.id[j]) return row_i.spring[k];
  const NeighborRow<double> row_j = old.row(j);
  for (int k = 0; k < row_j.count; ++k)
    if (row_j.partner_id[k] == g.id[i]) return -row_j.spring[k];
  return Vec3<double>{0, 0, 0};
}

}  // namespace

int slab_axis(const GrainArrays<double>& g, const GridGeometry& geo) {
  const int longest = geo.dims[0] >= geo.dims[1] && geo.dims[0] >= geo.dims[2] ? 0
                                                                               : (geo.dims[1] >= geo.dims[2] ? 1 : 2);
  const double* along[3] = {g.x, g.y, g.z};
  int best = longest;
  double best_share = 0.5;  // an axis must do at least twice as well as grains in no order
  for (int a = 0; a < 3; ++a) {
    if (a == longest || 2 * geo.dims[a] < geo.dims[longest] || geo.dims[a] < 2) continue;
    // Consecutive grains in different layers, against 1 − 1/layers for grains in no order.
    std::int64_t changes = 0;
    for (int i = 1; i < g.n; ++i) changes += grid_coord(geo, a, along[a][i]) != grid_coord(geo, a, along[a][i - 1]);
    const double share = static_cast<double>(changes) / std::max(1, g.n - 1) / (1.0 - 1.0 / geo.dims[a]);
    if (share < best_share) best = a, best_share = share;
  }
  return best;
}

void rebuild_half_list(const GrainArrays<double>& g, double skin, NeighborList& list, GrainSlabs& slabs, CellGrid& grid,
                       int threads) {
  const int n = g.n;
  double rmax = 0;
  for (int i = 0; i < n; ++i) rmax = std::max(rmax, g.radius[i]);
  build_cell_grid(g, 2.0 * rmax + skin, grid);  // a cell is at least one cut-off wide

  // Slab of each grain: its cell layer across the axis slab_axis() picks.
  const GridGeometry& geo = grid.geometry;
  const int axis = slab_axis(g, geo);
  const double* along = axis == 0 ? g.x : (axis == 1 ? g.y : g.z);
  std::vector<std::int32_t> slab(n);
  for (int i = 0; i < n; ++i) slab[i] = grid_coord(geo, axis, along[i]);
  const auto owns = [&slab](int i, int j) { return slab[j] > slab[i] || (slab[j] == slab[i] && j > i); };

  // The slabs: a counting sort of the grains by slab (stable: ascending index within a slab).
  const int layers = geo.dims[axis];
  slabs.start.assign(static_cast<std::size_t>(layers) + 1, 0);
  for (int i = 0; i < n; ++i) ++slabs.start[slab[i] + 1];
  for (int s = 0; s < layers; ++s) slabs.start[s + 1] += slabs.start[s];
  std::vector<std::int32_t> fill(slabs.start.begin(), slabs.start.end() - 1);
  slabs.grains.resize(n);
  std::vector<std::int32_t> row_of(n);
  for (int i = 0; i < n; ++i) row_of[i] = fill[slab[i]], slabs.grains[fill[slab[i]]++] = i;

  // Pass 1: count the pairs each grain owns, by slot (rows are stored in slab order, so that the threads
  // of the force loop write their springs apart in memory).
  std::vector<std::int64_t> count(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int q = 0; q < n; ++q) {
    const int i = slabs.grains[q];
    std::int64_t c = 0;
    for_each_candidate(g, geo, grid, i, skin, [&](int j) { c += owns(i, j) ? 1 : 0; });
    count[q + 1] = c;
  }
  for (int q = 0; q < n; ++q) count[q + 1] += count[q];

  // Pass 2: fill, in the candidate order of the full list.
  NeighborList next;
  next.offset = count;
  next.row_of = std::move(row_of);
  next.partner.resize(count[n]);
  next.partner_id.resize(count[n]);
  next.spring.resize(count[n]);
  const bool have_old = list.offset.size() == static_cast<std::size_t>(n) + 1;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int q = 0; q < n; ++q) {
    const int i = slabs.grains[q];
    std::int64_t e = next.offset[q];
    for_each_candidate(g, geo, grid, i, skin, [&](int j) {
      if (!owns(i, j)) return;
      next.partner[e] = j;
      next.partner_id[e] = g.id[j];
      next.spring[e] = carried_half_spring(list, have_old, g, i, j);
      ++e;
    });
  }
  list = std::move(next);
}

}  // namespace sg
