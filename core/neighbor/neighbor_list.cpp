#include "core/neighbor/neighbor_list.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sg {

void build_cell_grid(const ParticleState& s, double min_cell, CellGrid& g) {
  const std::size_t n = s.size();
  Vec3<double> lo{std::numeric_limits<double>::max()}, hi{-std::numeric_limits<double>::max()};
  for (std::size_t i = 0; i < n; ++i) {
    lo = glm::min(lo, Vec3<double>{s.x[i], s.y[i], s.z[i]});
    hi = glm::max(hi, Vec3<double>{s.x[i], s.y[i], s.z[i]});
  }
  if (n == 0) lo = hi = Vec3<double>{0, 0, 0};
  const Vec3<double> extent = hi - lo;
  // Enlarge cells until the grid holds at most ~2n + 8 cells.
  const double max_cells = 2.0 * static_cast<double>(n) + 8.0;
  double cell = min_cell;
  auto cells_for = [&](double c) {
    return (std::floor(extent.x / c) + 1) * (std::floor(extent.y / c) + 1) * (std::floor(extent.z / c) + 1);
  };
  while (cells_for(cell) > max_cells) cell *= 1.26;
  g.origin = lo;
  g.cell_size = cell;
  g.nx = static_cast<int>(std::floor(extent.x / cell)) + 1;
  g.ny = static_cast<int>(std::floor(extent.y / cell)) + 1;
  g.nz = static_cast<int>(std::floor(extent.z / cell)) + 1;
  const std::size_t cells = static_cast<std::size_t>(g.nx) * g.ny * g.nz;

  std::vector<std::int32_t> cell_of(n);
  g.cell_start.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(g.nx - 1, static_cast<int>((s.x[i] - lo.x) / cell));
    const int cy = std::min(g.ny - 1, static_cast<int>((s.y[i] - lo.y) / cell));
    const int cz = std::min(g.nz - 1, static_cast<int>((s.z[i] - lo.z) / cell));
    cell_of[i] = (cz * g.ny + cy) * g.nx + cx;
    ++g.cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  std::vector<std::int32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  g.sorted.resize(n);
  for (std::size_t i = 0; i < n; ++i) g.sorted[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
}

namespace {

// Visit the candidate partners of grain i in a fixed order (cells by z, y, x, then by index).
template <class F>
void for_each_candidate(const ParticleState& s, const CellGrid& g, std::size_t i, double skin, F&& f) {
  const int cx = std::min(g.nx - 1, static_cast<int>((s.x[i] - g.origin.x) / g.cell_size));
  const int cy = std::min(g.ny - 1, static_cast<int>((s.y[i] - g.origin.y) / g.cell_size));
  const int cz = std::min(g.nz - 1, static_cast<int>((s.z[i] - g.origin.z) / g.cell_size));
  for (int z = std::max(0, cz - 1); z <= std::min(g.nz - 1, cz + 1); ++z)
    for (int y = std::max(0, cy - 1); y <= std::min(g.ny - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(g.nx - 1, cx + 1); ++x) {
        const int c = (z * g.ny + y) * g.nx + x;
        for (int k = g.cell_start[c]; k < g.cell_start[c + 1]; ++k) {
          const std::size_t j = static_cast<std::size_t>(g.sorted[k]);
          if (j == i) continue;
          const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
          const double reach = s.radius[i] + s.radius[j] + skin;
          if (dx * dx + dy * dy + dz * dz < reach * reach) f(j);
        }
      }
}

}  // namespace

void rebuild_neighbor_list(const ParticleState& s, double skin, const std::vector<char>& reset,
                           NeighborList& list, CellGrid& grid, int threads) {
  const std::size_t n = s.size();
  double rmax = 0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, s.radius[i]);
  build_cell_grid(s, 2.0 * rmax + skin, grid);

  // Pass 1: count partners per grain.
  std::vector<std::int64_t> count(n + 1, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
    std::int64_t c = 0;
    for_each_candidate(s, grid, static_cast<std::size_t>(i), skin, [&](std::size_t) { ++c; });
    count[i + 1] = c;
  }
  for (std::size_t i = 0; i < n; ++i) count[i + 1] += count[i];

  // Pass 2: fill, carrying springs over from the old list by partner id.
  NeighborList next;
  next.offset = count;
  next.partner.resize(count[n]);
  next.partner_id.resize(count[n]);
  next.spring.assign(count[n], Vec3<double>{0, 0, 0});
  const bool have_old = list.offset.size() == n + 1;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
    std::int64_t k = next.offset[i];
    for_each_candidate(s, grid, static_cast<std::size_t>(i), skin, [&](std::size_t j) {
      next.partner[k] = static_cast<std::int32_t>(j);
      next.partner_id[k] = s.id[j];
      if (have_old && !reset[i] && !reset[j]) {
        for (std::int64_t o = list.offset[i]; o < list.offset[i + 1]; ++o)
          if (list.partner_id[o] == s.id[j]) {
            next.spring[k] = list.spring[o];
            break;
          }
      }
      ++k;
    });
  }
  list = std::move(next);
}

}  // namespace sg
