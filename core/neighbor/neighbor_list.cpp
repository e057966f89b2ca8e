#include "core/neighbor/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sg {

namespace {

// The arrays the neighbour search reads, as the shared routines take them. They only read positions,
// radii, ids and reset flags: the const_casts give no write access to anything.
GrainArrays<double> search_arrays(const ParticleState& s, const std::vector<std::uint8_t>& reset) {
  GrainArrays<double> g;
  g.n = static_cast<int>(s.size());
  g.x = const_cast<double*>(s.x.data()), g.y = const_cast<double*>(s.y.data()), g.z = const_cast<double*>(s.z.data());
  g.radius = const_cast<double*>(s.radius.data());
  g.id = const_cast<std::int32_t*>(s.id.data());
  g.reset = const_cast<std::uint8_t*>(reset.data());
  return g;
}

}  // namespace

void build_cell_grid(const GrainArrays<double>& s, double min_cell, CellGrid& g) {
  const int n = s.n;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (int i = 0; i < n; ++i) {
    const double p[3] = {s.x[i], s.y[i], s.z[i]};
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  }
  g.geometry = grid_geometry(lo, hi, min_cell, n);
  const GridGeometry& geo = g.geometry;
  const std::size_t cells = static_cast<std::size_t>(geo.dims[0]) * geo.dims[1] * geo.dims[2];

  std::vector<std::int32_t> cell_of(n);
  g.cell_start.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell_of[i] = grid_cell_of(geo, s.x[i], s.y[i], s.z[i]);
    ++g.cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  std::vector<std::int32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  g.sorted.resize(n);
  for (int i = 0; i < n; ++i) g.sorted[fill[cell_of[i]]++] = i;
}

void build_cell_grid(const ParticleState& s, double min_cell, CellGrid& g) {
  const std::vector<std::uint8_t> no_reset(s.size(), 0);
  build_cell_grid(search_arrays(s, no_reset), min_cell, g);
}

void rebuild_neighbor_list(const GrainArrays<double>& g, double skin, NeighborList& list, CellGrid& grid, int threads) {
  const int n = g.n;
  double rmax = 0;
  for (int i = 0; i < n; ++i) rmax = std::max(rmax, g.radius[i]);
  build_cell_grid(g, 2.0 * rmax + skin, grid);

  // Pass 1: count partners per grain (a row with no room only counts).
  std::vector<std::int64_t> count(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i)
    count[i + 1] = build_neighbor_row(g, grid.geometry, grid, i, skin, NeighborRow<double>{}, NeighborRow<double>{});
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];

  // Pass 2: fill, carrying springs over from the old list (the same grains in the same order) by
  // partner id.
  NeighborList next;
  next.offset = count;
  next.partner.resize(count[n]);
  next.partner_id.resize(count[n]);
  next.spring.assign(count[n], Vec3<double>{0, 0, 0});
  const bool have_old = list.offset.size() == static_cast<std::size_t>(n) + 1;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) {
    NeighborRow<double> old;
    if (have_old && !g.reset[i]) old = list.row(i);
    build_neighbor_row(g, grid.geometry, grid, i, skin, old, next.row(i));
  }
  list = std::move(next);
}

void rebuild_neighbor_list(const ParticleState& s, double skin, const std::vector<std::uint8_t>& reset,
                           NeighborList& list, CellGrid& grid, int threads) {
  if (reset.size() != s.size()) throw std::invalid_argument("rebuild_neighbor_list: one reset flag per grain");
  rebuild_neighbor_list(search_arrays(s, reset), skin, list, grid, threads);
}

}  // namespace sg
