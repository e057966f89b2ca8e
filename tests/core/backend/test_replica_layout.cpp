// The host-side bookkeeping of replicas (core/backend/replica_layout.h): the check that scenes can share
// a run, the fixed-order chunks of the per-replica reductions, the cell cap of one grid per replica and
// what a removal does to the replicas' slices; and the grids numbered in one cell index space
// (GridGeometry::first_cell) that keep the CUDA backend's replicas apart.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "core/backend/replica_layout.h"
#include "core/neighbor/neighbor_build.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

TEST(ReplicaLayout, ChunksNeverStraddleTwoReplicasAndOneReplicaHasThePlainBlocks) {
  // Replicas of 300, 0, 256 and 1 grains, chunks of 256.
  const ReductionChunks c = reduction_chunks({0, 300, 300, 556, 557}, 256);
  EXPECT_EQ(c.begin, (std::vector<std::int32_t>{0, 256, 300, 556, 557}));
  EXPECT_EQ(c.segment, (std::vector<std::int32_t>{0, 0, 2, 3}));
  EXPECT_EQ(c.first_chunk, (std::vector<std::int32_t>{0, 2, 2, 3, 4}));
  // One segment: chunk k is block k of a plain reduction, [256 k, 256 (k + 1)) up to n.
  const ReductionChunks one = reduction_chunks({0, 600}, 256);
  EXPECT_EQ(one.begin, (std::vector<std::int32_t>{0, 256, 512, 600}));
  EXPECT_EQ(one.first_chunk, (std::vector<std::int32_t>{0, 3}));
  const ReductionChunks none = reduction_chunks({0, 0}, 256);
  EXPECT_EQ(none.chunks(), 0);
  EXPECT_EQ(none.begin, (std::vector<std::int32_t>{0}));
  EXPECT_EQ(none.first_chunk, (std::vector<std::int32_t>{0, 0}));
}

TEST(ReplicaLayout, TheCellCapIsTheSumOfTheReplicasCaps) {
  EXPECT_EQ(replica_cell_cap({0, 1000}), max_grid_cells(1000));
  EXPECT_EQ(replica_cell_cap({0, 300, 300, 556}), max_grid_cells(300) + max_grid_cells(0) + max_grid_cells(256));
}

TEST(ReplicaLayout, ARemovalKeepsReplicasContiguousAndShiftsTheOthers) {
  // Replicas [0, 3), [3, 5), [5, 9): replica 0 loses grain 1, replica 1 everything, replica 2 nothing.
  const ReplicaRemoval plan = plan_replica_removal({0, 3, 5, 9}, {1, 0, 1, 0, 0, 1, 1, 1, 1});
  EXPECT_EQ(plan.kept, (std::vector<std::int32_t>{0, 2, 5, 6, 7, 8}));
  EXPECT_EQ(plan.first, (std::vector<std::size_t>{0, 2, 2, 6}));
  EXPECT_EQ(plan.lost, (std::vector<char>{1, 1, 0}));
  EXPECT_EQ(plan.shift, (std::vector<std::int32_t>{0, -1, -3}));
  EXPECT_THROW(plan_replica_removal({0, 3}, {1, 1}), std::invalid_argument);
}

TEST(ReplicaLayout, ScenesThatDifferInPhysicsAreRefusedByIndexWithTheBackendsName) {
  const Scene a = test::load(test::kUnnamedHopper);
  Scene b = a, c = a;
  b.walls[b.outlet_wall].slot_half_width *= 2;  // walls may differ
  b.grains.pop_back();                          // and grains
  EXPECT_NO_THROW(check_replicas_share_physics({a, b}, true, "cuda"));
  c.gravity.z *= 2;
  try {
    check_replicas_share_physics({a, b, c}, true, "cuda");
    FAIL() << "a replica with another gravity was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cuda backend: replica 2 differs from replica 0", 0), 0u) << e.what();
  }
  c = a;
  c.rotation = false;
  EXPECT_THROW(check_replicas_share_physics({a, c}, true, "cpu"), std::invalid_argument);
}

// Two grids in one index space: the second's cells follow the first's, so a grain of one is never a
// candidate of the other, whatever their coordinates.
TEST(ReplicaLayout, GridsNumberedOneAfterAnotherKeepTheirCellsApart) {
  const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
  GridGeometry first = grid_geometry(lo, hi, 0.5, 100), second = first;
  second.first_cell = grid_cell_count(first);
  EXPECT_EQ(grid_cell_count(first), 27);
  EXPECT_EQ(grid_cell_of(first, 1.0, 1.0, 1.0), 26);
  EXPECT_EQ(grid_cell_of(second, 0.0, 0.0, 0.0), 27);
  EXPECT_EQ(grid_cell_of(second, 1.0, 1.0, 1.0), 53);
  // Grains 0 and 1 at the same spot, grain 0 in the first grid's cells, grain 1 in the second's.
  std::vector<double> x{0.5, 0.5}, y{0.5, 0.5}, z{0.5, 0.5}, radius{0.1, 0.1};
  std::vector<std::int32_t> id{0, 0};
  std::vector<std::uint8_t> reset{0, 0};
  GrainArrays<double> g;
  g.n = 2, g.x = x.data(), g.y = y.data(), g.z = z.data(), g.radius = radius.data(), g.id = id.data();
  g.reset = reset.data();
  struct TwoGrids {  // cell c holds grain 0 if c is the first grid's centre cell, grain 1 if the second's
    int centre0, centre1;
    int begin(int c) const { return c == centre0 ? 0 : c == centre1 ? 1 : 0; }
    int end(int c) const { return c == centre0 ? 1 : c == centre1 ? 2 : 0; }
    int grain(int k) const { return k; }
  } cells{grid_cell_of(first, 0.5, 0.5, 0.5), grid_cell_of(second, 0.5, 0.5, 0.5)};
  int seen = 0;
  for_each_candidate(g, first, cells, 0, 0.1, [&](int) { ++seen; });
  for_each_candidate(g, second, cells, 1, 0.1, [&](int) { ++seen; });
  EXPECT_EQ(seen, 0);
  // Both in the first grid's centre cell: they see each other.
  struct OneCell {
    int centre;
    int begin(int) const { return 0; }
    int end(int c) const { return c == centre ? 2 : 0; }
    int grain(int k) const { return k; }
  } together{cells.centre0};
  for_each_candidate(g, first, together, 0, 0.1, [&](int j) { seen += j == 1; });
  EXPECT_EQ(seen, 1);
}

}  // namespace
}  // namespace sg
