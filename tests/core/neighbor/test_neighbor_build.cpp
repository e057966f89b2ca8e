// The shared neighbour-build routines (neighbor_build.h): the grid's cap and its growth, clamped cell
// coordinates, a row build that reports more partners than it has room for, springs carried by
// partner id (not by position in the row), and rows built into packed and column-major storage alike.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/neighbor/neighbor_build.h"

namespace sg {
namespace {

TEST(NeighborBuild, GridCellsAreCappedByGrowingThemBy1_26) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1.0, 1.0, 1.0};
  const GridGeometry small = grid_geometry(lo, hi, 0.5, 100);  // 3 x 3 x 3 = 27 cells fit under 208
  EXPECT_EQ(small.cell_size, 0.5);
  EXPECT_EQ(small.dims[0] * small.dims[1] * small.dims[2], 27);
  const GridGeometry capped = grid_geometry(lo, hi, 0.01, 100);  // 101³ cells would not
  EXPECT_LE(capped.dims[0] * capped.dims[1] * capped.dims[2], max_grid_cells(100));
  EXPECT_GT(capped.cell_size, 0.01);
  // The cell just too small for the cap is one growth step below the one chosen.
  const double below = capped.cell_size / 1.26;
  const double cells_below = (std::floor(1.0 / below) + 1) * (std::floor(1.0 / below) + 1) *
                             (std::floor(1.0 / below) + 1);
  EXPECT_GT(cells_below, max_grid_cells(100));
  const GridGeometry empty = grid_geometry(lo, hi, 0.1, 0);
  EXPECT_EQ(empty.dims[0] * empty.dims[1] * empty.dims[2], 1);
}

TEST(NeighborBuild, ABlownUpStateGetsAGridWithinTheCap) {
  // NaN and infinite bounds (a state that has blown up) and a huge finite one: every grid stays
  // within max_grid_cells, so no cell index can run past the cell arrays.
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  const double lo[3] = {0, nan, -inf}, hi[3] = {1e12, 0.01, inf};
  const GridGeometry g = grid_geometry(lo, hi, 0.005, 1000);
  EXPECT_LE(static_cast<double>(g.dims[0]) * g.dims[1] * g.dims[2], max_grid_cells(1000));
  for (int a = 0; a < 3; ++a) EXPECT_GE(g.dims[a], 1);
  EXPECT_EQ(g.dims[1], 1);
  EXPECT_EQ(g.dims[2], 1);
  EXPECT_EQ(grid_coord(g, 0, nan), 0);
  EXPECT_EQ(grid_coord(g, 0, inf), g.dims[0] - 1);
  EXPECT_EQ(grid_coord(g, 2, -inf), 0);
}

TEST(NeighborBuild, CellCoordinatesAreClampedToTheGrid) {
  GridGeometry g;
  g.cell_size = 0.1, g.dims[0] = 4, g.dims[1] = 1, g.dims[2] = 2;
  EXPECT_EQ(grid_coord(g, 0, 0.25), 2);
  EXPECT_EQ(grid_coord(g, 0, -1.0), 0);
  EXPECT_EQ(grid_coord(g, 0, 7.0), 3);
  EXPECT_EQ(grid_cell_of(g, 0.35, 0.0, 0.15), (1 * 1 + 0) * 4 + 3);
}

// Four grains on a line 1 mm apart (radius 0.4 mm): with a 0.3 mm skin each lists its neighbours.
struct Line {
  std::vector<double> x{0, 0.001, 0.002, 0.003}, y = std::vector<double>(4), z = std::vector<double>(4);
  std::vector<double> radius = std::vector<double>(4, 0.0004);
  std::vector<std::int32_t> id{20, 21, 22, 23};
  std::vector<std::uint8_t> reset = std::vector<std::uint8_t>(4, 0);
  GrainArrays<double> arrays() {
    GrainArrays<double> g;
    g.n = 4, g.x = x.data(), g.y = y.data(), g.z = z.data(), g.radius = radius.data();
    g.id = id.data(), g.reset = reset.data();
    return g;
  }
};
// Every grain in one cell, in index order.
struct OneCell {
  int begin(int) const { return 0; }
  int end(int) const { return 4; }
  int grain(int k) const { return k; }
};
GridGeometry one_cell() {
  GridGeometry g;
  g.cell_size = 1.0;
  return g;
}

TEST(NeighborBuild, ARowWithoutRoomCountsAndARowWithRoomListsInCellOrder) {
  Line s;
  const NeighborRow<double> none;
  EXPECT_EQ(build_neighbor_row(s.arrays(), one_cell(), OneCell{}, 1, 0.0003, none, none), 2);
  std::vector<std::int32_t> partner(1, -1), pid(1, -1);
  std::vector<Vec3<double>> spring(1);
  const NeighborRow<double> one{partner.data(), pid.data(), spring.data(), 1, 1};
  EXPECT_EQ(build_neighbor_row(s.arrays(), one_cell(), OneCell{}, 1, 0.0003, none, one), 2);  // overflow: 2 > 1
  EXPECT_EQ(partner[0], 0);
  EXPECT_EQ(pid[0], 20);
}

TEST(NeighborBuild, SpringsFollowThePartnerIdIntoPackedAndColumnMajorRows) {
  Line s;
  // Grain 2's old row lists 3 then 1 (another order than the new build's), with distinct springs.
  std::vector<std::int32_t> old_partner{3, 1}, old_id{23, 21};
  std::vector<Vec3<double>> old_spring{{3e-7, 0, 0}, {1e-7, 0, 0}};
  const NeighborRow<double> old{old_partner.data(), old_id.data(), old_spring.data(), 1, 2};
  EXPECT_EQ(carried_spring(old, 21), (Vec3<double>{1e-7, 0, 0}));
  EXPECT_EQ(carried_spring(old, 20), (Vec3<double>{0, 0, 0}));
  // Packed row.
  std::vector<std::int32_t> p(2), pid(2);
  std::vector<Vec3<double>> sp(2);
  EXPECT_EQ(build_neighbor_row(s.arrays(), one_cell(), OneCell{}, 2, 0.0003, old,
                               {p.data(), pid.data(), sp.data(), 1, 2}),
            2);
  EXPECT_EQ(p, (std::vector<std::int32_t>{1, 3}));
  EXPECT_EQ(sp[0], old_spring[1]);
  EXPECT_EQ(sp[1], old_spring[0]);
  // Column-major row of grain 2 in a list of 4 grains x 2 entries: entries at 2 and 6.
  std::vector<std::int32_t> cp(8, -1), cid(8, -1);
  std::vector<Vec3<double>> csp(8, Vec3<double>{9, 9, 9});
  EXPECT_EQ(build_neighbor_row(s.arrays(), one_cell(), OneCell{}, 2, 0.0003, old,
                               {cp.data() + 2, cid.data() + 2, csp.data() + 2, 4, 2}),
            2);
  EXPECT_EQ(cp[2], 1);
  EXPECT_EQ(cp[6], 3);
  EXPECT_EQ(csp[2], sp[0]);
  EXPECT_EQ(csp[6], sp[1]);
  EXPECT_EQ(cp[3], -1);
  // A teleported partner brings no history.
  s.reset[3] = 1;
  build_neighbor_row(s.arrays(), one_cell(), OneCell{}, 2, 0.0003, old, {p.data(), pid.data(), sp.data(), 1, 2});
  EXPECT_EQ(sp[0], old_spring[1]);
  EXPECT_EQ(sp[1], (Vec3<double>{0, 0, 0}));
}

TEST(NeighborBuild, ListCapacityHasAQuarterOfHeadroomUnlessTight) {
  EXPECT_EQ(list_capacity_for(40, false), 54);
  EXPECT_EQ(list_capacity_for(40, true), 40);
}

}  // namespace
}  // namespace sg
