// The CUDA backend holding replicas of a scene (one set of kernel launches for all): replica r must give,
// to the bit, what its scene gives alone on the GPU — through settling, the outlet opening, a relocation
// and a removal, in the step graph and the stepwise path, with a list that overflows — must never feel
// another replica's grains, and must stay within the one-ulp yardstick of the CPU backend's replicas.
// Three test hoppers of different sizes (each more than a block of 256 grains, so that replicas share
// blocks of every kernel), outlets and fills. The GPU tests skip, with the reason, without a GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/hopper_builder.h"
#include "support/gpu_skip.h"
#include "support/replica_runs.h"
#include "support/scene_samples.h"
#include "support/state_compare.h"

namespace sg {
namespace {

using test::replica_view;
using test::ReplicaRuns;
using test::same_bits_by_id;

constexpr std::uint64_t kBlock = 1000;  // steps between comparisons (dt = 7.7 µs)
constexpr int kClosedBlocks = 1;        // the outlet opens after these
constexpr int kBlocks = 6;              // 0.046 s

BackendOptions options(const std::string& precision) {
  BackendOptions opt;
  opt.threads = 2;
  opt.precision = precision;
  return opt;
}

void open_outlet(Backend& b, const Scene& s) { b.set_slot_open(s.outlet_wall, true); }

// Runs the replicas' scenario (settle, open, flow) on the runs, calling check(block) after each block.
template <class Check>
void run_scenario(ReplicaRuns& runs, const Scene& s, Check&& check) {
  for (int k = 0; k < kBlocks; ++k) {
    runs.advance(kBlock);
    if (k + 1 == kClosedBlocks) runs.same([&](int, Backend& b) { open_outlet(b, s); });
    check(k);
  }
}

// Grains of each replica whose centre is below the outlet plate (z = 0).
std::vector<int> discharged(Backend& b) {
  std::vector<int> out;
  for (int r = 0; r < b.replica_count(); ++r) {
    const ParticleView v = replica_view(b, r);
    out.push_back(static_cast<int>(std::count_if(v.z, v.z + v.count, [](double z) { return z < 0; })));
  }
  return out;
}

// Per replica and block: the largest distance, in d, between the CPU run of its scene and the run with
// every grain moved by one ulp of x (the divergence that rounding alone grows to).
std::vector<std::vector<double>> one_ulp_yardsticks(const std::vector<Scene>& scenes) {
  std::vector<std::vector<double>> out;
  for (const Scene& s : scenes) {
    ReplicaRuns pair("cpu", {s}, options(""));
    pair.alone[0] = make_backend("cpu", test::nudged_by_one_ulp(s), options(""));
    std::vector<double> d;
    run_scenario(pair, s, [&](int) {
      d.push_back(test::max_position_difference(pair.batch->host_view(), pair.alone[0]->host_view()));
    });
    out.push_back(d);
  }
  return out;
}

// The three replicas on a lattice of 1.4 d: the closest grains are about 0.2 d apart, so a list's
// first build has short rows, which grow as the fills fall and pack.
std::vector<Scene> loose_hopper_replicas() {
  return {test::hopper_replica(230, 0.012, 11, 1.4), test::hopper_replica(170, 0.010, 12, 1.4),
          test::hopper_replica(210, 0.016, 13, 1.4)};
}
constexpr std::uint64_t kLooseSteps = 6000;  // the overflowing-list test's steps

// The most grains that one grain has within a skin (gap < skin x the larger diameter): a list row's length.
long longest_row(const ParticleView& v, double skin) {
  long longest = 0;
  for (std::size_t i = 0; i < v.count; ++i) {
    long row = 0;
    for (std::size_t j = 0; j < v.count; ++j) {
      const double gap = std::hypot(v.x[i] - v.x[j], v.y[i] - v.y[j], v.z[i] - v.z[j]) - v.radius[i] - v.radius[j];
      row += j != i && gap < skin * 2 * std::max(v.radius[i], v.radius[j]);
    }
    longest = std::max(longest, row);
  }
  return longest;
}

// The loose fills of the overflowing-list test fit their hoppers, start with no contact and rows that
// are shorter than those of the packed fills after that test's steps (so a tight list must grow).
TEST(CudaReplicasScene, LooseFillsStartApartAndPackOnTheCpu) {
  const std::vector<Scene> scenes = loose_hopper_replicas();
  auto cpu = make_backend("cpu", scenes, options(""));
  const double skin = scenes[0].neighbor_skin;
  std::vector<long> first;
  for (int r = 0; r < 3; ++r) first.push_back(longest_row(replica_view(*cpu, r), skin));
  cpu->advance(1);
  auto touching = [&](int r) {
    const ParticleView v = replica_view(*cpu, r);
    return std::count_if(v.contacts, v.contacts + v.count, [](std::int32_t c) { return c > 0; });
  };
  for (int r = 0; r < 3; ++r) EXPECT_EQ(touching(r), 0) << "replica " << r << " at the start";
  cpu->advance(kLooseSteps - 1);
  for (int r = 0; r < 3; ++r) {
    const ParticleView v = replica_view(*cpu, r);
    const long last = longest_row(v, skin);
    std::printf("replica %d: longest row %ld at the start, %ld after %llu steps; %ld of %zu grains touching\n", r,
                first[r], last, static_cast<unsigned long long>(kLooseSteps), static_cast<long>(touching(r)), v.count);
    EXPECT_GT(last, first[r]) << "replica " << r;
  }
}

// The scenario reaches what the GPU tests compare: every replica drops grains through its own outlet
// (the widest the most), so that a wrong outlet of one replica (another replica's, or none) shows.
TEST(CudaReplicasScene, EachReplicaDischargesThroughItsOwnOutletOnTheCpu) {
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  auto cpu = make_backend("cpu", scenes, options(""));
  for (int k = 0; k < kBlocks; ++k) {
    cpu->advance(kBlock);
    if (k + 1 == kClosedBlocks) open_outlet(*cpu, scenes[0]);
  }
  const std::vector<int> out = discharged(*cpu);
  for (int r = 0; r < 3; ++r) {
    std::printf("replica %d (outlet %.3f m): %d of %zu grains below the plate\n", r, scenes[r].hopper->outlet_width,
                out[r], scenes[r].grains.size());
    EXPECT_GE(out[r], 3) << "replica " << r;
  }
  EXPECT_GT(out[2], out[1]) << "the 16 mm outlet passes more than the 10 mm one";
  // The seeds give different fills.
  EXPECT_NE(scenes[0].grains[7].position.x, test::hopper_replica(300, 0.012, 99).grains[7].position.x);
}

TEST(CudaReplicas, EachReplicaGivesTheBitsOfItsSceneRunAloneOnTheGpu) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  for (const char* precision : {"double", "float"}) {
    SCOPED_TRACE(precision);
    ReplicaRuns gpu("cuda", scenes, options(precision));
    ASSERT_EQ(gpu.batch->replica_count(), 3);
    ASSERT_EQ(gpu.batch->grain_count(), 750u);
    auto expect_same = [&](const char* when) {
      for (int r = 0; r < 3; ++r)
        EXPECT_TRUE(same_bits_by_id(replica_view(*gpu.batch, r), gpu.alone[r]->host_view()))
            << "replica " << r << ", " << when;
    };
    run_scenario(gpu, scenes[0], [&](int k) { expect_same(("block " + std::to_string(k)).c_str()); });

    // Replica 1 relocates its grain id 4, replica 2 loses its grains ids 0..9, each through the batch's
    // indices and its alone backend's.
    gpu.same([&](int r, Backend& b) {
      const std::size_t first1 = r < 0 ? b.replica_first(1) : 0, first2 = r < 0 ? b.replica_first(2) : 0;
      if (r < 0 || r == 1) {
        const ParticleView v = r < 0 ? replica_view(b, 1) : b.host_view();
        for (std::size_t i = 0; i < v.count; ++i)
          if (v.id[i] == 4) b.relocate_grains({first1 + i}, {Vec3d{0.0, 0.006, 0.09}});
      }
      if (r < 0 || r == 2) {
        const ParticleView v = r < 0 ? replica_view(b, 2) : b.host_view();
        std::vector<char> keep(b.grain_count(), 1);
        for (std::size_t i = 0; i < v.count; ++i)
          if (v.id[i] < 10) keep[first2 + i] = 0;
        b.remove_grains(keep);
      }
    });
    EXPECT_EQ(gpu.batch->grain_count(), 740u);
    EXPECT_EQ(gpu.batch->replica_first(2), 470u);
    gpu.advance(1500);
    expect_same("after the relocation and the removal");
    std::uint64_t alone_rebuilds = 0;
    for (const auto& a : gpu.alone) alone_rebuilds += a->counters().neighbor_rebuilds;
    EXPECT_EQ(gpu.batch->counters().neighbor_rebuilds, alone_rebuilds) << "each replica rebuilt when it did alone";
    std::printf("%s: %llu replica rebuilds, %llu graph captures\n", precision,
                static_cast<unsigned long long>(alone_rebuilds),
                static_cast<unsigned long long>(gpu.batch->counters().graph_captures));
  }
}

// CPU replicas against GPU replicas in double: within 1e-9 d while the outlets are shut, and never more
// than 1e-9 d or kYardsticks times what one ulp in every grain grows to on the CPU alone, replica by
// replica (the yardstick, measured on the CPU: 9e-16 d after the closed 1,000 steps, growing to 5e-10,
// 3e-8 and 2e-9 d by step 6,000; a wrong wall or a grain of another replica would differ by a good part
// of an overlap, 1e-3 d, the first time it acted).
// The GPU rounds differently at every step (fused multiply-adds), not once by one ulp, so its
// distance from the CPU grows from more seeds than the yardstick's: on an H100 (2026-12-23) it reached
// 3.9 yardsticks by step 6,000 (7.4e-9 against 1.9e-9 d), still 5 orders below a wrong contact.
constexpr double kYardsticks = 10;

TEST(CudaReplicas, MatchTheCpuReplicasWithinTheOneUlpYardstick) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  const std::vector<std::vector<double>> ulp = one_ulp_yardsticks(scenes);
  auto cpu = make_backend("cpu", scenes, options("")), gpu = make_backend("cuda", scenes, options("double"));
  for (int k = 0; k < kBlocks; ++k) {
    cpu->advance(kBlock), gpu->advance(kBlock);
    if (k + 1 == kClosedBlocks) open_outlet(*cpu, scenes[0]), open_outlet(*gpu, scenes[0]);
    for (int r = 0; r < 3; ++r) {
      const double diff = test::max_position_difference(replica_view(*cpu, r), replica_view(*gpu, r));
      std::printf("replica %d, step %llu: max |x_cpu - x_gpu| = %.3g d (yardstick %.3g d)\n", r,
                  static_cast<unsigned long long>((k + 1) * kBlock), diff, ulp[r][k]);
      EXPECT_LT(diff, std::max(1e-9, kYardsticks * ulp[r][k]))
          << "replica " << r << " after " << (k + 1) * kBlock << " steps";
      if (k + 1 < kClosedBlocks) EXPECT_LT(diff, 1e-9) << "replica " << r << ", closed";
    }
  }
}

// SANDGLASS_CUDA_REBUILD=all: every replica rebuilds whenever one must. That changes only the listed
// non-touching pairs and the order of a grain's contacts, so each replica stays within its yardstick of
// its scene alone. The replicas of this scenario may well rebuild at the same steps (their fills fall
// and pack alike), so a grain of replica 1 alone is moved at the end: alone, only replica 1 rebuilds
// for it; in the batch all three do.
TEST(CudaReplicas, TheRebuildAllPolicyStaysWithinTheYardstick) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = test::three_hopper_replicas();
  const std::vector<std::vector<double>> ulp = one_ulp_yardsticks(scenes);
  setenv("SANDGLASS_CUDA_REBUILD", "all", 1);
  auto all = make_backend("cuda", scenes, options("double"));
  unsetenv("SANDGLASS_CUDA_REBUILD");
  ReplicaRuns gpu("cuda", scenes, options("double"));
  gpu.batch = std::move(all);
  auto rebuilds = [&] {
    std::uint64_t alone = 0;
    for (const auto& a : gpu.alone) alone += a->counters().neighbor_rebuilds;
    return std::make_pair(gpu.batch->counters().neighbor_rebuilds, alone);
  };
  run_scenario(gpu, scenes[0], [&](int k) {
    for (int r = 0; r < 3; ++r) {
      const double diff = test::max_position_difference(replica_view(*gpu.batch, r), gpu.alone[r]->host_view());
      EXPECT_LT(diff, std::max(1e-9, ulp[r][k])) << "replica " << r << " after block " << k;
    }
  });
  const auto before = rebuilds();
  std::printf("after the scenario: %llu replica rebuilds in the batch, %llu alone\n",
              static_cast<unsigned long long>(before.first), static_cast<unsigned long long>(before.second));
  EXPECT_GE(before.first, before.second);
  gpu.same([&](int r, Backend& b) {
    if (r == 0 || r == 2) return;
    const std::size_t first = r < 0 ? b.replica_first(1) : 0;
    const ParticleView v = r < 0 ? replica_view(b, 1) : b.host_view();
    for (std::size_t i = 0; i < v.count; ++i)
      if (v.id[i] == 4) b.relocate_grains({first + i}, {Vec3d{0.0, 0.006, 0.09}});
  });
  gpu.advance(1);
  const auto after = rebuilds();
  std::printf("after moving one grain of replica 1: %llu in the batch, %llu alone\n",
              static_cast<unsigned long long>(after.first), static_cast<unsigned long long>(after.second));
  EXPECT_EQ(after.second - before.second, 1u) << "alone, only replica 1 rebuilt for its moved grain";
  EXPECT_EQ(after.first - before.first, 3u) << "in the batch, every replica rebuilt with replica 1";
}

TEST(CudaReplicas, GrainsOfTwoReplicasAtTheSameSpotDoNotTouch) {
  SKIP_WITHOUT_GPU();
  // Replica 1 is replica 0 with every grain moved by 0.1 µm: each grain overlaps its twin of the other
  // replica almost completely (exactly coincident centres would give no contact normal). Apart, each
  // replica is its scene alone, forces included.
  const Scene a = test::hopper_replica(300, 0.012, 11);
  Scene b = a;
  for (ExplicitGrain& g : b.grains) g.position.x += 1e-7;
  ReplicaRuns gpu("cuda", {a, b}, options("double"));
  for (int r = 0; r < 2; ++r) EXPECT_TRUE(same_bits_by_id(replica_view(*gpu.batch, r), gpu.alone[r]->host_view()));
  gpu.advance(300);
  for (int r = 0; r < 2; ++r) EXPECT_TRUE(same_bits_by_id(replica_view(*gpu.batch, r), gpu.alone[r]->host_view()));
  // The twins really are on top of each other.
  const ParticleView v0 = gpu.alone[0]->host_view(), v1 = gpu.alone[1]->host_view();
  EXPECT_LT(test::max_position_difference(v0, v1), 1e-3);
}

// 2D replicas (physics.dimensions = 2, the planar kernels) in hoppers of different thickness: each
// replica's grains stay in its own plane (y = W/2 of its hopper) and give the bits of its scene alone.
TEST(CudaReplicas, PlanarReplicasStayInTheirOwnPlanes) {
  SKIP_WITHOUT_GPU();
  auto planar = [](const std::string& thickness, double outlet, std::uint64_t seed) {
    std::string text = test::edited(test::kUnnamedHopper, "[hopper]", "[physics]\ndimensions = 2\n\n[hopper]");
    text = test::edited(text, "thickness = 0.012", "thickness = " + thickness);
    text = test::edited(text, "count = 60", "count = 120");
    text = test::edited(text, "wall_material = \"perspex\"\n", "wall_material = \"perspex\"\nfill_spacing = 1.05\n");
    Scene s = test::load(text);
    s.walls[s.outlet_wall].slot_half_width = 0.5 * outlet;
    s.hopper->outlet_width = outlet;
    double top_z = 0;
    if (!refill_hopper(s, seed, top_z)) throw std::runtime_error("the 2D fill does not fit");
    return s;
  };
  const std::vector<Scene> scenes = {planar("0.012", 0.012, 21), planar("0.016", 0.016, 22)};
  ReplicaRuns gpu("cuda", scenes, options("double"));
  gpu.advance(1000);
  gpu.same([&](int, Backend& b) { open_outlet(b, scenes[0]); });
  gpu.advance(3000);
  for (int r = 0; r < 2; ++r) {
    const ParticleView v = replica_view(*gpu.batch, r);
    EXPECT_TRUE(same_bits_by_id(v, gpu.alone[r]->host_view())) << "replica " << r;
    const double plane = scenes[r].grains[0].position.y;
    EXPECT_EQ(std::count(v.y, v.y + v.count, plane), static_cast<long>(v.count)) << "replica " << r;
  }
}

// The step graph, the stepwise path and a list with no headroom (it overflows inside the graph as the
// fills pack, while other replicas keep their rows) give the same bits with replicas too. The fills
// start loose (loose_hopper_replicas) so that the list's longest row grows after its first build.
TEST(CudaReplicas, StepGraphStepwisePathAndOverflowingListGiveTheSameBits) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = loose_hopper_replicas();
  BackendOptions stepwise = options("double"), tight = options("double");
  stepwise.cuda_graph = false;
  tight.tight_list = true;
  auto graph = make_backend("cuda", scenes, options("double"));
  auto step = make_backend("cuda", scenes, stepwise), packed = make_backend("cuda", scenes, tight);
  for (std::uint64_t n : {1u, 2u, 7u, 64u, 500u, 1426u, 4000u}) graph->advance(n), step->advance(n), packed->advance(n);
  for (int r = 0; r < 3; ++r) {
    EXPECT_TRUE(same_bits_by_id(replica_view(*graph, r), replica_view(*step, r))) << "stepwise, replica " << r;
    EXPECT_TRUE(same_bits_by_id(replica_view(*graph, r), replica_view(*packed, r))) << "tight list, replica " << r;
  }
  EXPECT_EQ(graph->counters().neighbor_rebuilds, step->counters().neighbor_rebuilds);
  EXPECT_GT(packed->counters().list_growths, 1u);
  EXPECT_EQ(step->counters().graph_captures, 0u);
}

TEST(CudaReplicas, ReplicasThatCannotShareARunAreRefusedByIndex) {
  SKIP_WITHOUT_GPU();
  const Scene a = test::hopper_replica(100, 0.012, 1);
  Scene b = test::hopper_replica(100, 0.012, 2), c = a;
  b.dt *= 0.5;
  c.walls.pop_back();
  auto refusal = [](const std::vector<Scene>& scenes) {
    try {
      make_backend("cuda", scenes, options("double"));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal({a, a, b}).find("replica 2 differs from replica 0"), std::string::npos) << refusal({a, a, b});
  EXPECT_NE(refusal({a, c}).find("replica 1 has"), std::string::npos) << refusal({a, c});
}

}  // namespace
}  // namespace sg
