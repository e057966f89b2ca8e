// The neighbour build, written once for both backends: the cell grid's geometry (cell size, the cap
// on the number of cells and its growth factor), the candidate search over the 27 cells around a
// grain, and the row build that carries each pair's tangential spring over by partner id. The CPU
// backend calls these from its OpenMP loops (neighbor_list.cpp), the CUDA backend from its kernels
// (neighbor_kernels.cu); they differ only in how a list row and a cell's grains are stored.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/physics/hd.h"
#include "core/state/grain_arrays.h"

namespace sg {

// One grain's row of a Verlet list, wherever it is stored: entry k is at [k * stride] of each
// pointer (CPU: rows packed one after another, stride 1; CUDA: column-major, stride n).
template <class Real>
struct NeighborRow {
  std::int32_t* partner = nullptr;     // partner's index                                    (count)
  std::int32_t* partner_id = nullptr;  // partner's stable id, to carry springs across rebuilds (count)
  Vec3<Real>* spring = nullptr;        // tangential spring ξ of this side of the contact, m (count)
  int stride = 1;
  int count = 0;  // entries in the row (for a row being built: the room it has)
};

// The grid: cubic cells of `cell_size` from `origin`, dims[0] x dims[1] x dims[2] cells, cell
// (cx, cy, cz) at index first_cell + (cz * dims[1] + cy) * dims[0] + cx. Computed in double on both
// backends, so that the grid does not depend on the backend's precision. first_cell numbers several
// grids in one cell index space (the CUDA backend's replicas: replica r's cells follow replica r − 1's,
// so that one sort by cell keeps each replica's grains together); a lone grid starts at 0.
struct GridGeometry {
  double origin[3] = {0, 0, 0};  // lower corner, m
  double cell_size = 0;          // m
  int dims[3] = {1, 1, 1};
  int first_cell = 0;  // index of cell (0, 0, 0)
};

// The largest number of cells a grid may have for n grains: a few far-flung grains cannot exhaust
// memory, and the CUDA backend sizes its cell arrays and sort keys once from it.
SG_HD int max_grid_cells(int n) { return 2 * n + 8; }

// Cells no smaller than min_cell (m) over the box [lo, hi], enlarged by 1.26 until there are at most
// max_grid_cells(n). n = 0 gives one cell at the origin. An axis whose extent is not a finite number
// ≥ 0 (a state that has blown up: NaN or infinite positions) gets one cell from 0, so that the grid
// stays within max_grid_cells and the health check, not the rebuild, reports the state.
SG_HD GridGeometry grid_geometry(const double lo[3], const double hi[3], double min_cell, int n) {
  double ext[3];
  GridGeometry grid;
  for (int a = 0; a < 3; ++a) {
    ext[a] = n ? hi[a] - lo[a] : 0.0, grid.origin[a] = n ? lo[a] : 0.0;
    if (!(ext[a] >= 0.0 && ext[a] <= 1e300 && grid.origin[a] >= -1e300 && grid.origin[a] <= 1e300))
      ext[a] = 0.0, grid.origin[a] = 0.0;
  }
  const double max_cells = static_cast<double>(max_grid_cells(n));
  double cell = min_cell;
  while ((floor(ext[0] / cell) + 1) * (floor(ext[1] / cell) + 1) * (floor(ext[2] / cell) + 1) > max_cells) cell *= 1.26;
  grid.cell_size = cell;
  for (int a = 0; a < 3; ++a) grid.dims[a] = static_cast<int>(floor(ext[a] / cell)) + 1;
  return grid;
}

// The cell coordinate of p along axis a, clamped to the grid (NaN: 0).
SG_HD int grid_coord(const GridGeometry& grid, int a, double p) {
  const double q = (p - grid.origin[a]) / grid.cell_size;
  if (!(q >= 0.0)) return 0;
  return q < static_cast<double>(grid.dims[a]) ? static_cast<int>(q) : grid.dims[a] - 1;
}
SG_HD int grid_cell_index(const GridGeometry& grid, int cx, int cy, int cz) {
  return grid.first_cell + (cz * grid.dims[1] + cy) * grid.dims[0] + cx;
}
// The number of cells of the grid (at most max_grid_cells(n) for a grid_geometry() of n grains).
SG_HD int grid_cell_count(const GridGeometry& grid) { return grid.dims[0] * grid.dims[1] * grid.dims[2]; }
template <class Real>
SG_HD int grid_cell_of(const GridGeometry& grid, Real x, Real y, Real z) {
  return grid_cell_index(grid, grid_coord(grid, 0, double(x)), grid_coord(grid, 1, double(y)),
                         grid_coord(grid, 2, double(z)));
}

// Calls visit(j) for every grain j != i closer than r_i + r_j + skin, in a fixed order: cells by z, y,
// x, then the cell's grains in the order `cells` keeps them. `cells` gives a cell's slots
// [begin(c), end(c)) and the grain in a slot, grain(k).
template <class Real, class Cells, class Visit>
SG_HD_LOOP_BODY void for_each_candidate(const GrainArrays<Real>& g, const GridGeometry& grid, const Cells& cells, int i,
                                        Real skin, Visit&& visit) {
  const Vec3<Real> xi{g.x[i], g.y[i], g.z[i]};
  const Real ri = g.radius[i];
  const int cx = grid_coord(grid, 0, double(xi.x)), cy = grid_coord(grid, 1, double(xi.y));
  const int cz = grid_coord(grid, 2, double(xi.z));
  for (int z = cz > 0 ? cz - 1 : 0; z <= (cz + 1 < grid.dims[2] ? cz + 1 : cz); ++z)
    for (int y = cy > 0 ? cy - 1 : 0; y <= (cy + 1 < grid.dims[1] ? cy + 1 : cy); ++y)
      for (int x = cx > 0 ? cx - 1 : 0; x <= (cx + 1 < grid.dims[0] ? cx + 1 : cx); ++x) {
        const int c = grid_cell_index(grid, x, y, z);
        for (int k = cells.begin(c), end = cells.end(c); k < end; ++k) {
          const int j = cells.grain(k);
          if (j == i) continue;
          const Vec3<Real> d = xi - Vec3<Real>{g.x[j], g.y[j], g.z[j]};
          const Real reach = ri + g.radius[j] + skin;
          if (glm::dot(d, d) < reach * reach) visit(j);
        }
      }
}

// The spring the pair with partner `partner_id` had in `old` (a row of the previous list), or 0.
template <class Real>
SG_HD Vec3<Real> carried_spring(const NeighborRow<Real>& old, int partner_id) {
  for (int k = 0; k < old.count; ++k)
    if (old.partner_id[k * old.stride] == partner_id) return old.spring[k * old.stride];
  return Vec3<Real>{0, 0, 0};
}

// Builds grain i's row into `out` (room for out.count entries; out.count = 0 only counts) and returns
// how many partners i has, which may exceed the room (the caller grows the list). Springs come from
// `old` (i's row in the previous list; count 0 when i has no history to keep) unless the partner was
// teleported (g.reset).
template <class Real, class Cells>
SG_HD_LOOP_BODY int build_neighbor_row(const GrainArrays<Real>& g, const GridGeometry& grid, const Cells& cells, int i,
                                       Real skin, const NeighborRow<Real>& old, const NeighborRow<Real>& out) {
  int count = 0;
  for_each_candidate(g, grid, cells, i, skin, [&](int j) {
    if (count < out.count) {
      const int e = count * out.stride;
      out.partner[e] = j;
      out.partner_id[e] = g.id[j];
      out.spring[e] = g.reset[j] ? Vec3<Real>{0, 0, 0} : carried_spring(old, g.id[j]);
    }
    ++count;
  });
  return count;
}

// Entries per grain of a column-major list that must hold `need` partners: a quarter more, so that
// a packing that grows slowly does not grow the list at every rebuild; `tight` gives exactly need.
SG_HD int list_capacity_for(int need, bool tight) { return tight ? need : need + need / 4 + 4; }

// The capacity a fresh column-major list starts with.
inline constexpr int kInitialListCapacity = 16;

}  // namespace sg
