// CPU backend with replicas: independent copies of a scene in one backend, advanced by the same loops.
// Replica r must give, to the bit, what its scene gives alone — through settling, the outlet opening, a
// relocation and a removal — and must never feel another replica's grains.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/backend/cpu/cpu_backend.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

// The 60-grain test hopper with another seed, outlet width (m) and grain count.
Scene hopper(int seed, const std::string& outlet, int count) {
  std::string text = test::edited(test::kUnnamedHopper, "seed = 7", "seed = " + std::to_string(seed));
  text = test::edited(text, "outlet_width = 0.012", "outlet_width = " + outlet);
  text = test::edited(text, "count = 60", "count = " + std::to_string(count));
  return test::load(text);
}

// Every array of grains [first, first + count) of `batch` equals the whole of `alone`, bit for bit.
void expect_same_bits(const ParticleView& batch, std::size_t first, const ParticleView& alone, int replica) {
  ASSERT_EQ(batch.count >= first + alone.count, true) << "replica " << replica;
  const double* const b[] = {batch.x,  batch.y,  batch.z,  batch.vx, batch.vy, batch.vz,     batch.wx,
                             batch.wy, batch.wz, batch.fx, batch.fy, batch.fz, batch.radius, batch.mass};
  const double* const a[] = {alone.x,  alone.y,  alone.z,  alone.vx, alone.vy, alone.vz,     alone.wx,
                             alone.wy, alone.wz, alone.fx, alone.fy, alone.fz, alone.radius, alone.mass};
  for (int f = 0; f < 14; ++f)
    EXPECT_EQ(std::memcmp(b[f] + first, a[f], alone.count * sizeof(double)), 0)
        << "replica " << replica << " field " << f;
  EXPECT_EQ(std::memcmp(batch.contacts + first, alone.contacts, alone.count * sizeof(std::int32_t)), 0)
      << "replica " << replica;
  EXPECT_EQ(std::memcmp(batch.id + first, alone.id, alone.count * sizeof(std::int32_t)), 0) << "replica " << replica;
}

TEST(CpuReplicas, EachReplicaGivesTheBitsOfItsSceneRunAlone) {
  const std::vector<Scene> scenes = {hopper(7, "0.012", 60), hopper(8, "0.010", 50), hopper(9, "0.016", 70)};
  BackendOptions opt;
  opt.threads = 2;
  CpuBackend batch(scenes, opt);
  std::vector<std::unique_ptr<CpuBackend>> alone;
  for (const Scene& s : scenes) alone.push_back(std::make_unique<CpuBackend>(s, opt));
  ASSERT_EQ(batch.replica_count(), 3);
  ASSERT_EQ(batch.grain_count(), 180u);

  // The same history for the batch and for each scene alone: settle, open the outlet, flow.
  auto both = [&](auto&& command) {
    command(static_cast<Backend&>(batch), -1);
    for (int r = 0; r < 3; ++r) command(static_cast<Backend&>(*alone[r]), r);
  };
  both([](Backend& b, int) { b.advance(1500); });
  const int outlet = scenes[0].outlet_wall;
  ASSERT_GE(outlet, 0);
  both([&](Backend& b, int) { b.set_slot_open(outlet, true); });
  both([](Backend& b, int) { b.advance(1500); });
  for (int r = 0; r < 3; ++r) expect_same_bits(batch.host_view(), batch.replica_first(r), alone[r]->host_view(), r);

  // Replica 1 relocates its grain 4 (the batch's grain first(1) + 4); replica 2 loses its grains 0..9.
  const std::size_t first1 = batch.replica_first(1), first2 = batch.replica_first(2);
  const Vec3d spot{0.0, 0.006, 0.09};
  batch.relocate_grains({first1 + 4}, {spot});
  alone[1]->relocate_grains({4}, {spot});
  std::vector<char> keep(batch.grain_count(), 1), keep2(alone[2]->grain_count(), 1);
  for (int k = 0; k < 10; ++k) keep[first2 + k] = 0, keep2[k] = 0;
  const std::uint64_t rebuilds = batch.counters().neighbor_rebuilds;
  batch.remove_grains(keep);
  alone[2]->remove_grains(keep2);
  EXPECT_EQ(batch.counters().neighbor_rebuilds, rebuilds + 1);  // only the replica that lost grains
  EXPECT_EQ(batch.replica_first(2), first2);
  EXPECT_EQ(batch.grain_count(), 170u);
  both([](Backend& b, int) { b.advance(1500); });
  for (int r = 0; r < 3; ++r) expect_same_bits(batch.host_view(), batch.replica_first(r), alone[r]->host_view(), r);
  // The replicas are not copies of each other: the test compares three different trajectories.
  EXPECT_NE(alone[0]->host_view().z[0], alone[1]->host_view().z[0]);
  std::uint64_t solo_rebuilds = 0;
  for (const auto& a : alone) solo_rebuilds += a->counters().neighbor_rebuilds;
  EXPECT_EQ(batch.counters().neighbor_rebuilds, solo_rebuilds);  // each rebuilt exactly when it did alone
}

TEST(CpuReplicas, GrainsOfTwoReplicasAtTheSameSpotDoNotTouch) {
  // Replica 1 is replica 0 with every grain moved by 0.1 µm: each grain overlaps its twin of the other
  // replica almost completely (exactly coincident centres would give no contact normal, so the contact
  // law would skip them whether the replicas were apart or not). Apart, each replica is its scene alone.
  const Scene a = hopper(7, "0.012", 60);
  Scene b = a;
  for (ExplicitGrain& g : b.grains) g.position.x += 1e-7;
  BackendOptions opt;
  opt.threads = 2;
  CpuBackend batch({a, b}, opt);
  CpuBackend alone_a(a, opt), alone_b(b, opt);
  expect_same_bits(batch.host_view(), 0, alone_a.host_view(), 0);
  expect_same_bits(batch.host_view(), 60, alone_b.host_view(), 1);
  batch.advance(300), alone_a.advance(300), alone_b.advance(300);
  expect_same_bits(batch.host_view(), 0, alone_a.host_view(), 0);
  expect_same_bits(batch.host_view(), 60, alone_b.host_view(), 1);
  // And the twins really are on top of each other.
  const ParticleView v = batch.host_view();
  EXPECT_LT(std::abs(v.x[0] - v.x[60]) + std::abs(v.z[0] - v.z[60]), 1e-5);
}

TEST(CpuReplicas, ReplicasThatCannotShareARunAreRefusedByIndex) {
  Scene a = hopper(7, "0.012", 60), b = hopper(8, "0.012", 60);
  b.dt *= 0.5;
  try {
    CpuBackend batch({a, a, b}, BackendOptions{});
    FAIL() << "replicas with different time steps were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replica 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sg
