// The cases of `sandglass bench --specialisations`: pairs of the specialised and the general loop on
// one scene, and the GPU's cases on the wide hopper, whose scenes the loader accepts; the replica cases of
// `sandglass bench --replicas`.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/scene/scene_loader.h"
#include "core/sim/bench.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

std::string wide_hopper_text() {
  std::ifstream in(test::source_dir() + "/assets/scenes/bench/wide_hopper_1m.toml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(BenchCases, SpecialisationCasesComeInPairsOfOneScene) {
  const std::vector<BenchCase> small = specialisation_bench_cases(1.0);
  const std::vector<BenchCase> gpu = specialisation_bench_cases(1.0, wide_hopper_text());
  ASSERT_EQ(small.size(), 8u);
  ASSERT_EQ(gpu.size(), 16u);
  for (std::size_t k = 0; k < gpu.size(); k += 2) {
    EXPECT_FALSE(gpu[k].general_loop) << gpu[k].name;
    EXPECT_TRUE(gpu[k + 1].general_loop) << gpu[k + 1].name;
    EXPECT_EQ(gpu[k].scene_text, gpu[k + 1].scene_text) << gpu[k].name;
    EXPECT_EQ(gpu[k].rotation_off, gpu[k + 1].rotation_off) << gpu[k].name;
    EXPECT_EQ(gpu[k].frictionless, gpu[k + 1].frictionless) << gpu[k].name;
    if (k < small.size()) EXPECT_EQ(gpu[k].name, small[k].name);
  }
  EXPECT_EQ(gpu[8].name, "wide_hopper_1m/specialised");
  EXPECT_EQ(gpu[8].scene_name, "wide_hopper_1m.toml");
  EXPECT_TRUE(gpu[10].frictionless);
  EXPECT_TRUE(gpu[12].rotation_off);
}

// The 2D version of the wide hopper is a valid 2D scene of 250,000 grains (the loader checks the plane).
TEST(BenchCases, WideHopper2dLoads) {
  const std::vector<BenchCase> gpu = specialisation_bench_cases(1.0, wide_hopper_text());
  const BenchCase& flat = gpu[14];
  ASSERT_EQ(flat.name, "wide_hopper_2d_250k/specialised");
  const Scene s = load_scene_string(flat.scene_text, "<" + flat.name + ">").scene;
  EXPECT_EQ(s.dimensions, 2);
  EXPECT_EQ(s.grains.size(), 250000u);
  for (const auto& g : s.grains) ASSERT_EQ(g.position.y, s.grains[0].position.y);
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

TEST(BenchCases, ReplicaCasesTimeThatManyReplicasOfTheDefaultHopper) {
  const std::vector<BenchCase> cases = replica_bench_cases({1, 16}, 1.0);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].name, "hopper_default/discharging/replicas-1");
  EXPECT_EQ(cases[1].replicas, 16);
  EXPECT_EQ(cases[1].timed_steps, 20000);
  EXPECT_DOUBLE_EQ(cases[1].warmup_time, 0.6);
  // A short case on the 60-grain test hopper: the row counts every replica's grains.
  BenchCase c = cases[1];
  c.replicas = 3;
  c.scene_text = test::kNamedHopper;
  c.warmup_time = 0.002;
  c.timed_steps = 20;
  BackendOptions opt;
  opt.threads = 1;
  const BenchRow r = run_bench_case(c, "cpu", opt);
  EXPECT_EQ(r.replicas, 3);
  EXPECT_EQ(r.grains, 180);
  EXPECT_EQ(r.steps, 20);
}

}  // namespace
}  // namespace sg
