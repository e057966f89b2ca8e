// What the CUDA backend computes for each of its replicas on the device — totals, the stability check,
// the selections of the discharge and the recycling — against each replica's scene alone on the GPU, a
// removal that empties a replica, and the throughput that replicas reach (printed for
// docs/benchmarks.md). The GPU tests skip, with the reason, without a GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
#include "core/scene/scene_loader.h"
#include "core/sim/health_monitor.h"
#include "support/gpu_skip.h"
#include "support/replica_runs.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using test::replica_view;
using test::ReplicaRuns;
using test::same_bits_by_id;

BackendOptions double_options() {
  BackendOptions opt;
  opt.precision = "double";
  return opt;
}

std::vector<HealthLimits> limits_of(const std::vector<Scene>& scenes) {
  std::vector<HealthLimits> limits;
  for (const Scene& s : scenes) limits.push_back(health_limits(s));
  return limits;
}

// The same report to the bit: the segmented reductions sum each replica's chunks in the order of the
// reduction over that replica alone.
void expect_same_replica_report(const HealthReport& a, const HealthReport& b, int replica) {
  SCOPED_TRACE("replica " + std::to_string(replica));
  EXPECT_EQ(a.issue, b.issue);
  EXPECT_EQ(a.grain_id, b.grain_id);
  EXPECT_EQ(a.other_id, b.other_id);
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  EXPECT_EQ(a.potential_energy, b.potential_energy);
  EXPECT_EQ(a.total_mass, b.total_mass);
  EXPECT_EQ(a.fastest_id, b.fastest_id);
  EXPECT_EQ(a.fastest_speed, b.fastest_speed);
}

void expect_same_totals(const StateTotals& a, const StateTotals& b, int replica) {
  EXPECT_EQ(a.kinetic_translational, b.kinetic_translational) << "replica " << replica;
  EXPECT_EQ(a.kinetic_rotational, b.kinetic_rotational) << "replica " << replica;
  EXPECT_EQ(a.contacts, b.contacts) << "replica " << replica;
  EXPECT_EQ(a.above, b.above) << "replica " << replica;
}

TEST(CudaReplicaSampling, TotalsAndHealthOfEachReplicaAreThoseOfItsSceneAlone) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  ReplicaRuns gpu("cuda", scenes, double_options());
  gpu.advance(700);
  const std::vector<double> levels{0.02, 0.03, 0.04};
  const std::vector<StateTotals> totals = gpu.batch->replica_totals(levels);
  ASSERT_EQ(totals.size(), 3u);
  const std::vector<HealthLimits> limits = limits_of(scenes);
  const std::vector<HealthReport> health = gpu.batch->check_replica_health(limits, {1, 1, 1});
  for (int r = 0; r < 3; ++r) {
    expect_same_totals(totals[r], gpu.alone[r]->totals(levels[r]), r);
    EXPECT_GT(totals[r].contacts, 0);
    EXPECT_TRUE(health[r].ok()) << describe(health[r]);
    expect_same_replica_report(health[r], gpu.alone[r]->check_health(limits[r]), r);
  }
  // Inactive replicas are not checked; the check of all grains has every replica's mass.
  const std::vector<HealthReport> some = gpu.batch->check_replica_health(limits, {0, 1, 0});
  EXPECT_EQ(some[0].total_mass, 0.0);
  EXPECT_EQ(some[0].fastest_id, -1);
  expect_same_replica_report(some[1], health[1], 1);
  const HealthReport all = gpu.batch->check_health(limits[0]);
  EXPECT_NEAR(all.total_mass, health[0].total_mass + health[1].total_mass + health[2].total_mass,
              1e-12 * all.total_mass);
}

TEST(CudaReplicaSampling, AReplicaWithAnOverlappingPairReportsItWhileTheOthersAreHealthy) {
  SKIP_WITHOUT_GPU();
  std::vector<Scene> scenes = test::three_hopper_replicas();
  // Replica 1's grain 1 a tenth of a radius from grain 0: an overlap of 1.9 radii with it, far beyond
  // the limit, and at most a tenth of a radius with grain 0's neighbours (a nearly touching lattice).
  std::vector<ExplicitGrain>& g = scenes[1].grains;
  g[1].position = g[0].position + Vec3d{0.1 * g[0].radius, 0, 0};
  ReplicaRuns gpu("cuda", scenes, double_options());
  const std::vector<HealthLimits> limits = limits_of(scenes);
  const std::vector<HealthReport> health = gpu.batch->check_replica_health(limits, {1, 1, 1});
  EXPECT_TRUE(health[0].ok()) << describe(health[0]);
  EXPECT_TRUE(health[2].ok()) << describe(health[2]);
  ASSERT_EQ(health[1].issue, HealthIssue::GrainOverlap) << describe(health[1]);
  EXPECT_TRUE((health[1].grain_id == 0 && health[1].other_id == 1) ||
              (health[1].grain_id == 1 && health[1].other_id == 0))
      << describe(health[1]);
  for (int r = 0; r < 3; ++r) expect_same_replica_report(health[r], gpu.alone[r]->check_health(limits[r]), r);
  EXPECT_TRUE(gpu.batch->check_replica_health(limits, {1, 0, 1})[1].ok()) << "replica 1 inactive";
  // Over all grains against one set of limits: the first failure is replica 1's.
  const HealthReport all = gpu.batch->check_health(limits[1]);
  EXPECT_EQ(all.issue, HealthIssue::GrainOverlap);
  EXPECT_EQ(all.grain_id, health[1].grain_id);
}

// The discharge's and the recycling's selections span every replica, in backend indices; with
// replicas, field sums are left to the caller (host-view slices).
TEST(CudaReplicaSampling, SelectionsAreEachReplicasOwnInBackendIndices) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  ReplicaRuns gpu("cuda", scenes, double_options());
  gpu.advance(1000);
  gpu.same([&](int, Backend& b) { b.set_slot_open(scenes[0].outlet_wall, true); });
  gpu.advance(2000);
  const GrainSelection below = gpu.batch->grains_below(0.005);
  const TopLayer top = gpu.batch->top_layer(0.03);
  std::vector<std::size_t> below_alone, top_alone;
  for (int r = 0; r < 3; ++r) {
    const std::size_t first = gpu.batch->replica_first(r);
    for (std::size_t i : gpu.alone[r]->grains_below(0.005).index) below_alone.push_back(first + i);
    for (std::size_t i : gpu.alone[r]->top_layer(0.03).index) top_alone.push_back(first + i);
  }
  EXPECT_EQ(below.index, below_alone);
  EXPECT_EQ(top.index, top_alone);
  EXPECT_GT(below.size(), 0u);
  EXPECT_GT(top.index.size(), 0u);
}

TEST(CudaReplicaSampling, RemovingAWholeReplicaLeavesTheOthersGoing) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  ReplicaRuns gpu("cuda", scenes, double_options());
  gpu.advance(500);
  // Replica 1 loses every grain; replica 0 none; replica 2 its ids below 50 (and alone the same).
  {
    const std::size_t first2 = gpu.batch->replica_first(2);
    std::vector<char> keep(gpu.batch->grain_count(), 1);
    std::fill(keep.begin() + gpu.batch->replica_first(1), keep.begin() + first2, 0);
    const ParticleView v2 = replica_view(*gpu.batch, 2);
    for (std::size_t i = 0; i < v2.count; ++i)
      if (v2.id[i] < 50) keep[first2 + i] = 0;
    gpu.batch->remove_grains(keep);
    const ParticleView a2 = gpu.alone[2]->host_view();
    std::vector<char> keep2(a2.count, 1);
    for (std::size_t i = 0; i < a2.count; ++i) keep2[i] = a2.id[i] >= 50;
    gpu.alone[2]->remove_grains(keep2);
  }
  EXPECT_EQ(gpu.batch->replica_first(1), 300u);
  EXPECT_EQ(gpu.batch->replica_first(2), 300u);
  EXPECT_EQ(gpu.batch->grain_count(), 530u);
  auto expect_going = [&](const char* when) {
    EXPECT_TRUE(same_bits_by_id(replica_view(*gpu.batch, 0), gpu.alone[0]->host_view())) << when;
    EXPECT_TRUE(same_bits_by_id(replica_view(*gpu.batch, 2), gpu.alone[2]->host_view())) << when;
  };
  for (const std::uint64_t steps : {1u, 999u}) {
    gpu.batch->advance(steps), gpu.alone[0]->advance(steps), gpu.alone[2]->advance(steps);
    expect_going("after the removal");
  }
  // The empty replica's totals and report are empty, the others' those of their scenes alone.
  const std::vector<StateTotals> t = gpu.batch->replica_totals({0.0, 0.0, 0.0});
  EXPECT_EQ(t[1].contacts, 0.0);
  EXPECT_EQ(t[1].kinetic_translational, 0.0);
  EXPECT_EQ(t[1].above, 0);
  expect_same_totals(t[2], gpu.alone[2]->totals(0.0), 2);
  const std::vector<HealthLimits> limits = limits_of(scenes);
  const std::vector<HealthReport> h = gpu.batch->check_replica_health(limits, {1, 1, 1});
  EXPECT_TRUE(h[1].ok());
  EXPECT_EQ(h[1].total_mass, 0.0);
  EXPECT_EQ(h[1].fastest_id, -1);
  expect_same_replica_report(h[0], gpu.alone[0]->check_health(limits[0]), 0);
  // A relocation in replica 0, then everything removed: the backend still steps.
  gpu.batch->relocate_grains({0}, {Vec3d{0.0, 0.006, 0.09}});
  gpu.alone[0]->relocate_grains({0}, {Vec3d{0.0, 0.006, 0.09}});
  gpu.batch->advance(500), gpu.alone[0]->advance(500), gpu.alone[2]->advance(500);
  expect_going("after a relocation");
  gpu.batch->remove_grains(std::vector<char>(gpu.batch->grain_count(), 0));
  gpu.batch->advance(100);
  EXPECT_EQ(gpu.batch->grain_count(), 0u);
  for (int r = 0; r <= 3; ++r) EXPECT_EQ(gpu.batch->replica_first(r), 0u);
  EXPECT_EQ(gpu.batch->totals(0.0).contacts, 0.0);
}

// Particle-steps per second of the default hopper's replicas (3,000 grains each, each its own fill of a
// nearly touching lattice, with the outlet open, so that contacts and rebuilds act throughout), in
// float, per rebuild policy. Printed for docs/benchmarks.md; the targets (H100: R = 64 ≥ 1.5e9,
// R = 256 ≥ 2.5e9) are not asserted here: a timing depends on the machine.
TEST(CudaReplicaThroughput, DefaultHopperReplicasFillTheGpu) {
  SKIP_WITHOUT_GPU();
  const std::string text = test::edited(embedded_default_scene(), "[hopper]\n",
                                        "[hopper]\nfill_spacing = 1.05\nfill_lattice = \"staggered\"\n");
  const Scene base = load_scene_string(text, "dense hopper_default").scene;
  std::printf("replicas  grains  policy      steps  device s  particle-steps/s  rebuilds\n");
  for (const char* policy : {"own", "all"}) {
    for (int replicas : {1, 64, 256}) {
      std::vector<Scene> scenes;
      for (int r = 0; r < replicas; ++r) {
        Scene s = base;
        double top_z = 0;
        ASSERT_TRUE(refill_hopper(s, 1000 + r, top_z));
        scenes.push_back(s);
      }
      if (std::string(policy) == "all") setenv("SANDGLASS_CUDA_REBUILD", "all", 1);
      auto b = make_backend("cuda", scenes, BackendOptions{});
      unsetenv("SANDGLASS_CUDA_REBUILD");
      b->set_slot_open(base.outlet_wall, true);
      b->advance(1000);  // warm-up: graph capture, the list's growth
      const double dev0 = b->device_seconds();
      const std::uint64_t rebuilds0 = b->counters().neighbor_rebuilds;
      constexpr std::uint64_t kSteps = 2000;
      b->advance(kSteps);
      const double dev = b->device_seconds() - dev0;
      std::printf("%8d %7zu  %-10s %6llu %9.3f %17.3g %9llu\n", replicas, b->grain_count(), policy,
                  static_cast<unsigned long long>(kSteps), dev, double(b->grain_count()) * kSteps / dev,
                  static_cast<unsigned long long>(b->counters().neighbor_rebuilds - rebuilds0));
    }
  }
}

}  // namespace
}  // namespace sg
