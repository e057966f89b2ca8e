// The CPU backend's half list: every pair within reach once, in its owner's row (the lower slab, or
// the lower index within a slab), partners in the owner's slab or the next, the slabs covering every
// grain in ascending order; springs carried to a new owner with their sign turned, dropped for reset
// grains.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "core/neighbor/half_list.h"

namespace sg {
namespace {

struct Grains {
  std::vector<double> x, y, z, radius;
  std::vector<std::int32_t> id;
  std::vector<std::uint8_t> reset;
  GrainArrays<double> arrays() {
    GrainArrays<double> g;
    g.n = static_cast<int>(x.size());
    g.x = x.data(), g.y = y.data(), g.z = z.data(), g.radius = radius.data(), g.id = id.data(), g.reset = reset.data();
    return g;
  }
};

Grains random_grains(int n, std::uint64_t seed) {
  Grains s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 0.03), r(0.0008, 0.0012);
  for (int i = 0; i < n; ++i) {
    s.x.push_back(2 * u(rng)), s.y.push_back(0.3 * u(rng)), s.z.push_back(u(rng));  // longest along x
    s.radius.push_back(r(rng)), s.id.push_back(1000 + i), s.reset.push_back(0);
  }
  return s;
}

// slab of each grain, from the slabs
std::vector<int> slab_of(const GrainSlabs& slabs, int n) {
  std::vector<int> out(n, -1);
  for (int s = 0; s < slabs.count(); ++s)
    for (int q = slabs.start[s]; q < slabs.start[s + 1]; ++q) out[slabs.grains[q]] = s;
  return out;
}

constexpr double kSkin = 0.0005;

TEST(HalfList, ListsEveryPairOnceInItsOwnersRow) {
  Grains s = random_grains(900, 3);
  const GrainArrays<double> g = s.arrays();
  NeighborList list;
  GrainSlabs slabs;
  CellGrid grid;
  rebuild_half_list(g, kSkin, list, slabs, grid, 2);
  const int n = g.n;
  ASSERT_EQ(slabs.grains.size(), static_cast<std::size_t>(n));
  EXPECT_GT(slabs.count(), 4) << "the grid has several layers along x";
  const std::vector<int> slab = slab_of(slabs, n);
  for (int s = 0; s < slabs.count(); ++s)
    for (int q = slabs.start[s] + 1; q < slabs.start[s + 1]; ++q) EXPECT_LT(slabs.grains[q - 1], slabs.grains[q]);
  std::map<std::pair<int, int>, int> listed;
  for (int i = 0; i < n; ++i) {
    ASSERT_GE(slab[i], 0) << "grain " << i << " is in no slab";
    for (auto e = list.row_begin(i); e < list.row_begin(i) + list.row_count(i); ++e) {
      const int j = list.partner[e];
      EXPECT_EQ(list.partner_id[e], s.id[j]);
      EXPECT_TRUE(slab[j] == slab[i] + 1 || (slab[j] == slab[i] && j > i)) << "pair " << i << ", " << j;
      ++listed[std::make_pair(std::min(i, j), std::max(i, j))];
    }
  }
  std::size_t pairs = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
      const double reach = s.radius[i] + s.radius[j] + kSkin;
      if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
      ++pairs;
      EXPECT_EQ(listed[std::make_pair(i, j)], 1) << "pair " << i << ", " << j;
    }
  EXPECT_EQ(list.entries(), pairs);
  for (int q = 1; q < n; ++q)  // rows stored in slab order
    EXPECT_EQ(list.row_begin(slabs.grains[q]),
              list.row_begin(slabs.grains[q - 1]) + list.row_count(slabs.grains[q - 1]));
  EXPECT_GT(pairs, 900u);  // real neighbourhoods
}

TEST(HalfList, SpringsFollowTheirPairToItsNewOwnerTurnedAndResetGrainsLoseThem) {
  Grains s = random_grains(600, 4);
  NeighborList list;
  GrainSlabs slabs;
  CellGrid grid;
  rebuild_half_list(s.arrays(), kSkin, list, slabs, grid, 1);
  // A spring for each pair from the owner's side, keyed by (owner id, partner id).
  std::map<std::pair<int, int>, Vec3<double>> spring;
  for (std::size_t i = 0; i < s.x.size(); ++i)
    for (auto e = list.row_begin(i); e < list.row_begin(i) + list.row_count(i); ++e) {
      list.spring[e] = Vec3<double>{1e-9 * s.id[i], 1e-9 * list.partner_id[e], 1e-9 * static_cast<double>(e)};
      spring[std::make_pair(s.id[i], list.partner_id[e])] = list.spring[e];
    }
  // Mirrored along x, the slabs run the other way: every pair across two slabs changes owner.
  for (double& x : s.x) x = 0.06 - x;
  s.reset[7] = 1;
  rebuild_half_list(s.arrays(), kSkin, list, slabs, grid, 2);
  int kept = 0, turned = 0;
  for (std::size_t i = 0; i < s.x.size(); ++i)
    for (auto e = list.row_begin(i); e < list.row_begin(i) + list.row_count(i); ++e) {
      const int a = s.id[i], b = list.partner_id[e];
      const Vec3<double> got = list.spring[e];
      if (i == 7 || list.partner[e] == 7) {
        EXPECT_TRUE(got == Vec3<double>(0, 0, 0)) << "pair with the reset grain";
      } else if (spring.count(std::make_pair(a, b))) {
        EXPECT_TRUE(got == spring[std::make_pair(a, b)]);
        ++kept;
      } else {
        ASSERT_TRUE(spring.count(std::make_pair(b, a))) << "pair " << a << ", " << b << " was not listed before";
        EXPECT_TRUE(got == -spring[std::make_pair(b, a)]);
        ++turned;
      }
    }
  EXPECT_GT(kept, 50);
  EXPECT_GT(turned, 50);
}

// A bed numbered layer by layer from the bottom, a little wider than tall: its slabs are its layers
// (z), not the longest axis (x), so that a run of slabs is a run of indices. Shuffled, the same grains
// are cut across x; a thin axis is never taken.
TEST(HalfList, SlabsAreCutAcrossTheAxisTheGrainsAreNumberedAlongWhereItIsNearlyTheLongest) {
  Grains s;
  for (int layer = 0; layer < 30; ++layer)
    for (int k = 0; k < 36; ++k)
      for (int w = 0; w < 3; ++w) {
        s.x.push_back(0.0021 * k + 0.0002 * (layer % 2)), s.y.push_back(0.0021 * w), s.z.push_back(0.0020 * layer);
        s.radius.push_back(0.001), s.id.push_back(static_cast<std::int32_t>(s.id.size())), s.reset.push_back(0);
      }
  CellGrid grid;
  build_cell_grid(s.arrays(), 0.0025, grid);
  const GridGeometry& geo = grid.geometry;
  ASSERT_GT(geo.dims[0], geo.dims[2]) << "x is the longest";
  EXPECT_EQ(slab_axis(s.arrays(), geo), 2);
  NeighborList list;
  GrainSlabs slabs;
  rebuild_half_list(s.arrays(), kSkin, list, slabs, grid, 1);
  EXPECT_EQ(slabs.count(), geo.dims[2]);
  for (int q = 1; q < s.arrays().n; ++q) EXPECT_LT(slabs.grains[q - 1], slabs.grains[q]) << "rows in index order";
  // Shuffled: no axis has the grains in its order.
  std::mt19937 rng(5);
  std::vector<int> order(s.x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), rng);
  Grains t = s;
  for (std::size_t i = 0; i < order.size(); ++i) t.x[i] = s.x[order[i]], t.y[i] = s.y[order[i]], t.z[i] = s.z[order[i]];
  EXPECT_EQ(slab_axis(t.arrays(), geo), 0);
  // Numbered plane by plane across y (3 grains deep), each plane column by column: only x and y have
  // the grains in order, and y is too thin to be cut.
  Grains u = s;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::make_pair(s.y[a], std::make_pair(s.x[a], s.z[a])) <
           std::make_pair(s.y[b], std::make_pair(s.x[b], s.z[b]));
  });
  for (std::size_t i = 0; i < order.size(); ++i) u.x[i] = s.x[order[i]], u.y[i] = s.y[order[i]], u.z[i] = s.z[order[i]];
  EXPECT_EQ(slab_axis(u.arrays(), geo), 0);
}

}  // namespace
}  // namespace sg
