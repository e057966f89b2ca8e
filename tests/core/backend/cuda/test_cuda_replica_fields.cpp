// The CUDA backend samples the fields of all its replicas on the device, each on its own grid, in one
// set of launches: each replica's sums must be, to the bit, those of its scene alone on the GPU (a
// cell's grains are added in the order they have alone), through the backend and through a Simulation
// of replicas (the sums split per replica, a stopped replica's share dropped). The GPU tests skip, with
// the reason, without a GPU.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "core/backend/backend.h"
#include "core/sim/simulation.h"
#include "core/stats/fields.h"
#include "support/gpu_skip.h"
#include "support/replica_runs.h"

namespace sg {
namespace {

using test::ReplicaRuns;

BackendOptions double_precision() {
  BackendOptions opt;
  opt.precision = "double";
  return opt;
}

// Replica r's grid: cells of 4 + r mm over the hopper (different shapes, so a wrong grid shows).
FieldGridParams grid_of(int r) {
  FieldGrid g;
  g.cell = 0.004 + 0.001 * r;
  g.u0 = -0.02, g.z0 = -0.004, g.nu = int(0.04 / g.cell) + 1, g.nz = int(0.1 / g.cell), g.thickness = 0.012;
  return g.params();
}

TEST(CudaReplicaFields, EachReplicasSumsAreItsSceneAloneBits) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  ReplicaRuns gpu("cuda", scenes, double_precision());
  const std::vector<double> eps{0.05, 0.1};
  const std::vector<FieldGridParams> grids{grid_of(0), grid_of(1), grid_of(2)};
  EXPECT_THROW(gpu.batch->sample_fields(grids[0], scenes[0].gravity, eps), std::invalid_argument) << "one grid for 3";
  gpu.advance(1000);
  gpu.same([&](int, Backend& b) { b.set_slot_open(scenes[0].outlet_wall, true); });
  for (int k = 0; k < 4; ++k) {
    gpu.advance(300);
    ASSERT_TRUE(gpu.batch->sample_fields(grids, scenes[0].gravity, eps));
    for (int r = 0; r < 3; ++r) ASSERT_TRUE(gpu.alone[r]->sample_fields(grids[r], scenes[0].gravity, eps));
  }
  std::vector<double> all;
  double snapshots = 0;
  ASSERT_TRUE(gpu.batch->take_field_sums(all, snapshots));
  EXPECT_EQ(snapshots, 4.0);
  std::size_t at = 0;
  double grains = 0;
  for (int r = 0; r < 3; ++r) {
    std::vector<double> alone;
    double n = 0;
    ASSERT_TRUE(gpu.alone[r]->take_field_sums(alone, n));
    ASSERT_LE(at + alone.size(), all.size());
    EXPECT_EQ(std::vector<double>(all.begin() + at, all.begin() + at + alone.size()), alone) << "replica " << r;
    for (std::size_t c = 0; c < alone.size(); c += kFieldSumsFixed + eps.size()) grains += alone[c + kSumGrains];
    at += alone.size();
  }
  EXPECT_EQ(at, all.size());
  EXPECT_GT(grains, 4.0 * 700) << "most grains are in the grids";
}

// Through Simulation: replicas of the test hopper with statistics from 0.02 s after the outlet opens.
TEST(CudaReplicaFields, ASimulationOfReplicasGivesEachItsFieldsAlone) {
  SKIP_WITHOUT_GPU();
  std::vector<Scene> scenes = test::three_hopper_replicas();
  for (Scene& s : scenes) {
    s.hopper->settle_time = 0.01;
    s.steady_after = 0.005;
    s.statistics.sample_every = 0.001;
  }
  Simulation batch(scenes, "cuda", double_precision());
  batch.run_until(0.04);
  batch.finish();
  for (int r = 0; r < 3; ++r) {
    Simulation alone(scenes[r], "cuda", double_precision());
    alone.run_until(0.04);
    alone.finish();
    ASSERT_NE(batch.fields(r), nullptr);
    EXPECT_GT(alone.fields()->snapshot_weight(), 10.0);
    EXPECT_EQ(batch.fields(r)->snapshot_weight(), alone.fields()->snapshot_weight()) << "replica " << r;
    EXPECT_EQ(batch.fields(r)->sums(), alone.fields()->sums()) << "replica " << r;
  }
}

}  // namespace
}  // namespace sg
