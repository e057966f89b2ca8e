// Cell grid + Verlet list: the list equals a brute-force search, and springs survive rebuilds.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/neighbor/neighbor_list.h"

namespace sg {
namespace {

ParticleState scattered_grains(int n, std::uint64_t seed, double spread) {
  ParticleState s;
  s.resize(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, spread), r(0.0008, 0.0012);
  for (int i = 0; i < n; ++i) {
    s.x[i] = u(rng), s.y[i] = u(rng), s.z[i] = u(rng);
    s.radius[i] = r(rng);
    s.id[i] = 1000 + i;
  }
  return s;
}

TEST(NeighborList, MatchesBruteForce) {
  const ParticleState s = scattered_grains(800, 1, 0.03);
  const double skin = 0.0005;
  NeighborList list;
  CellGrid grid;
  rebuild_neighbor_list(s, skin, std::vector<std::uint8_t>(s.size(), 0), list, grid, 2);
  std::size_t total = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::set<int> expect, got;
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (i == j) continue;
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
      const double reach = s.radius[i] + s.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < reach * reach) expect.insert(static_cast<int>(j));
    }
    for (auto k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      got.insert(list.partner[k]);
      EXPECT_EQ(list.partner_id[k], s.id[list.partner[k]]);
    }
    EXPECT_EQ(got, expect) << "grain " << i;
    total += got.size();
  }
  EXPECT_GT(total, 800u);  // the test exercises real neighbourhoods
}

TEST(NeighborList, FarFlungGrainDoesNotExhaustTheGrid) {
  ParticleState s = scattered_grains(100, 2, 0.01);
  s.z[0] = 1e4;  // 10 km away
  NeighborList list;
  CellGrid grid;
  rebuild_neighbor_list(s, 0.0005, std::vector<std::uint8_t>(s.size(), 0), list, grid, 1);
  EXPECT_LE(static_cast<double>(grid.geometry.dims[0]) * grid.geometry.dims[1] * grid.geometry.dims[2], 2.0 * 100 + 8);
  EXPECT_EQ(list.offset[1] - list.offset[0], 0);
}

TEST(NeighborList, SpringsAreCarriedByPartnerIdAndDroppedForResetGrains) {
  const ParticleState s = scattered_grains(300, 3, 0.012);
  NeighborList list;
  CellGrid grid;
  std::vector<std::uint8_t> reset(s.size(), 0);
  rebuild_neighbor_list(s, 0.0005, reset, list, grid, 1);
  for (std::size_t k = 0; k < list.entries(); ++k) list.spring[k] = Vec3<double>{1e-6 * list.partner_id[k], 0, 0};
  reset[5] = 1;
  rebuild_neighbor_list(s, 0.0005, reset, list, grid, 2);
  int carried = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (auto k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const bool touches_reset = i == 5 || list.partner[k] == 5;
      EXPECT_EQ(list.spring[k].x, touches_reset ? 0.0 : 1e-6 * list.partner_id[k]);
      carried += !touches_reset;
    }
  EXPECT_GT(carried, 100);
}

}  // namespace
}  // namespace sg
