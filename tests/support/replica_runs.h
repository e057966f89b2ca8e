// Replicas of the test hopper (scene_samples.h) and the comparisons the replica tests of both backends
// make: a backend holding several replicas against each replica's scene run alone.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"

namespace sg::test {

// The 60-grain test hopper with `count` grains on a staggered lattice of `spacing` diameters (1.05: nearly
// touching), another outlet width (m) and the fill of `seed`.
Scene hopper_replica(int count, double outlet, std::uint64_t seed, double spacing = 1.05);

// Three such hoppers of 300, 170 and 280 grains, outlets of 12, 10 and 16 mm and fills 11, 12, 13: each
// more than a block of 256 grains, so that replicas share blocks of every kernel and span several.
std::vector<Scene> three_hopper_replicas();

// Replica r's grains of backend `b`, as a host view of their own (ids as the replica's scene numbers them).
ParticleView replica_view(Backend& b, int r);

// Grain by grain, matched by id: the same position, velocity, spin, force and contact count, to the bit.
// The failure names the first grain and field that differ, and how many grains do.
::testing::AssertionResult same_bits_by_id(const ParticleView& a, const ParticleView& b);

// Every grain moved by one ulp of x (towards +x): the divergence that rounding alone grows to is
// that of a run of `s` against a run of this (the "one-ulp yardstick").
Scene nudged_by_one_ulp(const Scene& s);

// A backend of one kind holding the scenes as replicas, and the scene of each replica run alone in
// backends of the same kind; `same` applies a command to all of them (the replica's index, or −1 for
// the batch, and the backend).
struct ReplicaRuns {
  std::unique_ptr<Backend> batch;
  std::vector<std::unique_ptr<Backend>> alone;
  ReplicaRuns(const std::string& kind, const std::vector<Scene>& scenes, const BackendOptions& opt);
  template <class Command>
  void same(Command&& command) {
    command(-1, *batch);
    for (std::size_t r = 0; r < alone.size(); ++r) command(static_cast<int>(r), *alone[r]);
  }
  void advance(std::uint64_t steps) {
    same([&](int, Backend& b) { b.advance(steps); });
  }
};

}  // namespace sg::test
