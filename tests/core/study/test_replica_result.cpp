// A study's replica results across a process boundary: packed and unpacked they are the same bits (the
// summary as summary.json writes it, the field sums and their snapshot weight); cut or mismatched bytes
// are refused; and the split of replicas over ranks is contiguous and balanced by grain count.
#include "core/study/replica_result.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "core/sim/simulation.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

RunSummary made_up_summary(int replica) {
  RunSummary s;
  s.scene = "study_hopper", s.scene_file = "dir/hopper.toml", s.backend = "cpu";
  s.seed = 123456789012345ULL + replica, s.threads = 3, s.grains = 61, s.grains_final = 59;
  s.steps = 98765, s.neighbor_rebuilds = 432, s.dt = 1.0 / 3e5, s.dt_over_rayleigh = 0.1234;
  s.rayleigh_time = 2.7e-5, s.contact_time = 1.1e-4, s.simulated_time = 0.85, s.wall_seconds = 3.25;
  s.step_seconds = 2.5, s.particle_steps_per_second = 1.7e6, s.discharged_grains = 17, s.discharged_mass = 0.0123;
  s.outlet_open_time = 0.4;
  s.flow_rate = {true, 0.0271, 0.0013, 0.5, 0.85, 36, 4, "block slopes"};
  s.steady.found = true, s.steady.start = 0.52, s.steady.block = 0.1;
  s.steady.rate = {true, 0.0268, 0.0011, 0.52, 0.85, 34, 3, "steady"};
  s.steady.first_half = {true, 0.027, 0.002, 0.52, 0.685, 17, 2, ""};
  s.steady.second_half = {false, 0, 0, 0.685, 0.85, 1, 0, "too short"};
  s.steady.drifting = true, s.steady.note = "drift";
  s.arch_heights = {
      {"free_fall", 0.0061}, {"contact_number", std::numeric_limits<double>::quiet_NaN()}, {"velocity", 0.0049}};
  s.warnings = {"one", "two, with \"quotes\"\nand a line"};
  s.replica = replica, s.replicas = 4, s.outlet_width = 0.012, s.unstable = replica == 1;
  s.instability = replica == 1 ? "speed 40 m/s above 20 m/s" : "";
  return s;
}

TEST(ReplicaResult, PackedAndUnpackedAreTheSameBits) {
  const Scene scene = test::load(test::study_hopper());
  ASSERT_TRUE(scene.statistics.enabled);
  std::vector<ReplicaResult> sent(2);
  for (int r = 0; r < 2; ++r) {
    sent[r].summary = made_up_summary(r);
    sent[r].grains_in_hopper = 40 + r;
  }
  sent[0].fields = std::make_unique<FieldAccumulator>(statistics_grid(scene), scene.gravity, scene.statistics.epsilons);
  std::vector<double> sums(sent[0].fields->sums().size());
  for (std::size_t i = 0; i < sums.size(); ++i) sums[i] = std::sqrt(static_cast<double>(i) + 0.1) / 3.0;
  sent[0].fields->add_sums(sums, 12.5);

  const std::vector<ReplicaResult> got = unpack_replica_results(pack_replica_results(sent), {scene, scene});
  ASSERT_EQ(got.size(), 2u);
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(summary_json(got[r].summary), summary_json(sent[r].summary)) << "replica " << r;
    EXPECT_EQ(got[r].summary.warnings, sent[r].summary.warnings);
    EXPECT_EQ(got[r].summary.steady.second_half.note, "too short");
    EXPECT_EQ(got[r].grains_in_hopper, 40 + r);
  }
  ASSERT_NE(got[0].fields, nullptr);
  EXPECT_EQ(got[1].fields, nullptr);
  EXPECT_EQ(got[0].fields->sums(), sent[0].fields->sums());  // bit for bit
  EXPECT_EQ(got[0].fields->snapshot_weight(), 12.5);
  EXPECT_EQ(fields_csv(*got[0].fields), fields_csv(*sent[0].fields));
}

TEST(ReplicaResult, RefusesCutOrMismatchedBytes) {
  const Scene scene = test::load(test::study_hopper());
  std::vector<ReplicaResult> sent(1);
  sent[0].summary = made_up_summary(0);
  sent[0].fields = std::make_unique<FieldAccumulator>(statistics_grid(scene), scene.gravity, scene.statistics.epsilons);
  const std::string bytes = pack_replica_results(sent);
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, bytes.size() / 2, bytes.size() - 1})
    EXPECT_THROW(unpack_replica_results(bytes.substr(0, cut), {scene}), std::runtime_error) << "cut at " << cut;
  EXPECT_THROW(unpack_replica_results(bytes + "x", {scene}), std::runtime_error);
  EXPECT_THROW(unpack_replica_results(bytes, {scene, scene}), std::runtime_error);
  // A grid other than the one the replica sampled.
  Scene coarser = scene;
  coarser.statistics.cell_size *= 2;
  EXPECT_THROW(unpack_replica_results(bytes, {coarser}), std::runtime_error);
}

TEST(ReplicaResult, SplitsReplicasContiguouslyBalancedByGrains) {
  using Offsets = std::vector<std::size_t>;
  EXPECT_EQ(split_by_weight({5, 5, 5, 5}, 1), (Offsets{0, 4}));
  EXPECT_EQ(split_by_weight({5, 5, 5, 5}, 2), (Offsets{0, 2, 4}));
  EXPECT_EQ(split_by_weight({5, 5, 5, 5, 5, 5}, 3), (Offsets{0, 2, 4, 6}));
  // A study's outlets grow: 2 seeds each of 100, 200, 700 grains → [100 100 200 200 700] [700] (1300
  // against 700 is nearer the even 1000 than 600 against 1400).
  EXPECT_EQ(split_by_weight({100, 100, 200, 200, 700, 700}, 2), (Offsets{0, 5, 6}));
  // More ranks than replicas: some shares are empty, none is cut.
  const Offsets many = split_by_weight({5, 5}, 4);
  ASSERT_EQ(many.size(), 5u);
  EXPECT_EQ(many.front(), 0u);
  EXPECT_EQ(many.back(), 2u);
  for (std::size_t p = 0; p + 1 < many.size(); ++p) EXPECT_LE(many[p], many[p + 1]);
  // Every share's weight within one replica of the ideal.
  const std::vector<std::int64_t> w = {30, 31, 32, 60, 61, 62, 90, 91, 92, 150, 151, 152};
  const double total = std::accumulate(w.begin(), w.end(), 0.0);
  const Offsets o = split_by_weight(w, 4);
  for (int p = 0; p < 4; ++p) {
    const double share = std::accumulate(w.begin() + o[p], w.begin() + o[p + 1], 0.0);
    EXPECT_LE(std::abs(share - total / 4), 152) << "rank " << p;
  }
  EXPECT_THROW(split_by_weight(w, 0), std::invalid_argument);
}

}  // namespace
}  // namespace sg
