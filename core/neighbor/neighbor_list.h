// Verlet neighbour list built on a uniform cell grid, with the tangential springs of its pairs.
//
// The list is "full": grain i lists every j with |x_i − x_j| < r_i + r_j + skin, and j lists i, so
// each grain's forces are a sum it computes alone, in a fixed order — deterministic for any thread
// count without atomics. Each entry carries the tangential spring of that side of the contact;
// contact_law.h keeps the two sides exact negatives of each other.
#pragma once

#include <cstdint>
#include <vector>

#include "core/neighbor/neighbor_build.h"
#include "core/physics/hd.h"
#include "core/state/particle_state.h"

namespace sg {

struct NeighborList {
  std::vector<std::int64_t> offset;      // row start per grain, entries of grain i are [offset[i], offset[i+1])  (n+1)
  std::vector<std::int32_t> partner;     // index of the partner grain                        (entries)
  std::vector<std::int32_t> partner_id;  // stable id of the partner, to carry springs across rebuilds  (entries)
  std::vector<Vec3<double>> spring;      // tangential spring ξ of the contact, m; 0 = not in contact  (entries)

  // The row of grain i where rows are stored in another order (the CPU's half list keeps them in slab
  // order, half_list.h); empty: row i. offset is indexed by row.
  std::vector<std::int32_t> row_of;  // (n or 0)

  std::size_t entries() const { return partner.size(); }
  std::int64_t row_begin(std::size_t i) const { return offset[row_of.empty() ? i : row_of[i]]; }
  int row_count(std::size_t i) const {
    const std::size_t r = row_of.empty() ? i : static_cast<std::size_t>(row_of[i]);
    return static_cast<int>(offset[r + 1] - offset[r]);
  }
  // Grain i's row as the shared routines see it (neighbor_build.h).
  NeighborRow<double> row(std::size_t i) {
    const std::int64_t b = row_begin(i);
    return {partner.data() + b, partner_id.data() + b, spring.data() + b, 1, row_count(i)};
  }
};

// Cell grid: grains sorted by cell with a counting sort (stable, so deterministic). The geometry is
// the shared grid_geometry() of neighbor_build.h.
struct CellGrid {
  GridGeometry geometry;
  std::vector<std::int32_t> cell_start;  // first sorted slot of each cell          (cells+1)
  std::vector<std::int32_t> sorted;      // grain indices ordered by cell           (n)

  // The cells as for_each_candidate() walks them.
  int begin(int c) const { return cell_start[c]; }
  int end(int c) const { return cell_start[c + 1]; }
  int grain(int k) const { return sorted[k]; }
};

// Build the grid for the grains of `s`, with cells no smaller than min_cell (m). The number of cells
// is capped near 2n by enlarging cells (max_grid_cells), so that a few far-flung grains cannot
// exhaust memory.
void build_cell_grid(const ParticleState& s, double min_cell, CellGrid& grid);

// Rebuild `list` for the current positions. Springs of pairs present in `list` before the call are
// kept (matched by partner id) unless either grain is flagged in `reset` (teleported grains; n flags).
void rebuild_neighbor_list(const ParticleState& s, double skin, const std::vector<std::uint8_t>& reset,
                           NeighborList& list, CellGrid& grid, int threads);

// The same for the grains that `g` points at (read: x, y, z, radius, id, reset), numbered 0 … g.n − 1:
// a backend's slice of its arrays (one replica) is listed on its own, as if it were alone.
void build_cell_grid(const GrainArrays<double>& g, double min_cell, CellGrid& grid);
void rebuild_neighbor_list(const GrainArrays<double>& g, double skin, NeighborList& list, CellGrid& grid, int threads);

}  // namespace sg
