// Checkpoints (core/sim/checkpoint.h): a run saved at any moment and restored into a Simulation made
// again from the same scenes continues to the same bits as the run uninterrupted (time series, grains,
// field sums), whatever the thread count; files of another build, cut short or corrupt are refused; a
// new run from a saved fill keeps its grains and takes its own walls.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/io/byte_stream.h"
#include "core/sim/checkpoint.h"
#include "core/version.h"
#include "support/checkpoint_runs.h"
#include "support/scene_samples.h"
#include "support/state_compare.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

using test::scenes_of;

Scene checkpoint_scene(const std::string& discharge, bool replicas) {
  return test::checkpoint_hopper(discharge, replicas);
}

BackendOptions threads(int n) {
  BackendOptions o;
  o.threads = n;
  return o;
}

CheckpointRecipe checkpoint_recipe() { return test::test_recipe("threads=2\n"); }

class CheckpointTest : public test::TempDirTest {
 protected:
  // The run to `end` uninterrupted, against one saved at `at` (2 threads) and continued in a new
  // Simulation on 1 thread.
  void expect_resumed_equals_uninterrupted(const Scene& scene, double at, double end) {
    const std::vector<Scene> scenes = scenes_of(scene);
    Simulation whole(scenes, "cpu", threads(2));
    whole.run(end, nullptr);

    const std::string file = path("at.sgc");
    {
      Simulation first(scenes, "cpu", threads(2));
      first.run_until(at);
      write_checkpoint(file, checkpoint_recipe(), first, {});
    }
    const Checkpoint c = read_checkpoint(file);
    EXPECT_EQ(c.recipe.scene_text, "# test");
    Simulation resumed(scenes, "cpu", threads(1));
    restore_checkpoint(c, resumed, {});
    EXPECT_EQ(resumed.steps(), c.recipe.step);
    resumed.run(end, nullptr);

    test::expect_same_run(resumed, whole);
  }
};

TEST_F(CheckpointTest, ARunSavedAtAnyMomentContinuesBitForBit) {
  const Scene recycling = checkpoint_scene("recycle", false);
  for (double at : {0.0, 0.031, 0.05, 0.0733}) {
    SCOPED_TRACE("saved at t = " + std::to_string(at));
    expect_resumed_equals_uninterrupted(recycling, at, 0.11);
  }
}

TEST_F(CheckpointTest, ReplicasAndDeletedGrainsContinueBitForBit) {
  expect_resumed_equals_uninterrupted(checkpoint_scene("recycle", true), 0.066, 0.11);
  expect_resumed_equals_uninterrupted(checkpoint_scene("delete", true), 0.071, 0.12);
}

TEST_F(CheckpointTest, FilesOfAnotherBuildCutShortOrCorruptAreRefused) {
  Simulation sim(scenes_of(checkpoint_scene("recycle", false)), "cpu", threads(1));
  sim.run_until(0.01);
  const std::string file = path("c.sgc");
  CheckpointRecipe other = checkpoint_recipe();
  other.build = "0.0.1 (someone else's)";
  write_checkpoint(file, other, sim, {});
  auto refusal = [](const std::string& f) {
    try {
      read_checkpoint(f);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string why = refusal(file);
  EXPECT_NE(why.find("written by Sandglass 0.0.1 (someone else's)"), std::string::npos) << why;
  EXPECT_NE(why.find(sandglass_version()), std::string::npos) << why;

  write_checkpoint(file, checkpoint_recipe(), sim, {});
  std::string bytes;
  ASSERT_TRUE(read_whole_file(file, bytes));
  EXPECT_EQ(refusal(file), "accepted");
  write_file_atomically(path("cut.sgc"), bytes.substr(0, bytes.size() / 2));
  why = refusal(path("cut.sgc"));
  EXPECT_NE(why.find("cut short"), std::string::npos) << why;
  std::string flipped = bytes;
  flipped[flipped.size() - 100] ^= 0x10;
  write_file_atomically(path("flipped.sgc"), flipped);
  why = refusal(path("flipped.sgc"));
  EXPECT_NE(why.find("corrupt"), std::string::npos) << why;
  write_file_atomically(path("scene.toml"), test::kNamedHopper);
  why = refusal(path("scene.toml"));
  EXPECT_NE(why.find("not a Sandglass checkpoint"), std::string::npos) << why;
  EXPECT_NE(refusal(path("missing.sgc")).find("cannot read"), std::string::npos);
}

TEST_F(CheckpointTest, AStateIsRefusedByARunItDoesNotFit) {
  Simulation one(scenes_of(checkpoint_scene("recycle", false)), "cpu", threads(1));
  one.run_until(0.01);
  write_checkpoint(path("one.sgc"), checkpoint_recipe(), one, {});
  const Checkpoint c = read_checkpoint(path("one.sgc"));
  Simulation three(scenes_of(checkpoint_scene("recycle", true)), "cpu", threads(1));
  try {
    restore_checkpoint(c, three, {});
    FAIL() << "a one-replica state restored into three replicas";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("replicas"), std::string::npos) << e.what();
  }
}

TEST_F(CheckpointTest, ANewRunFromASavedFillKeepsItsGrainsAndTakesItsOwnOutlet) {
  const Scene fill_scene = checkpoint_scene("recycle", false);
  Simulation fill(scenes_of(fill_scene), "cpu", threads(2));
  fill.run_until(0.04);  // settled, the gate still shut
  write_checkpoint(path("fill.sgc"), checkpoint_recipe(), fill, {});
  const ParticleState saved = copy_of(fill.replica_view(0));

  Scene wider = fill_scene;
  wider.hopper->outlet_width = 0.016;
  wider.walls[wider.outlet_wall].slot_half_width = 0.008;
  wider.hopper->settle_time = 0.0;  // opens at once
  wider.seed = 99;
  wider.grains.resize(40);  // whatever the scene's own fill, the saved grains replace it
  Simulation run(scenes_of(wider), "cpu", threads(1));
  const Checkpoint c = read_checkpoint(path("fill.sgc"));
  ByteReader in(c.simulation_state, "fill");
  run.continue_from(in);
  EXPECT_EQ(run.steps(), fill.steps());
  EXPECT_TRUE(run.outlet_open());
  EXPECT_EQ(run.outlet_open_time(), static_cast<double>(fill.steps()) * run.scene().dt);
  EXPECT_EQ(run.initial_grains(), 60);
  ASSERT_EQ(run.timeseries().size(), 1u);
  EXPECT_EQ(run.timeseries()[0].discharged_grains, 0);
  const ParticleView now = run.replica_view(0);
  ASSERT_EQ(now.count, saved.size());
  EXPECT_EQ(std::memcmp(now.x, saved.x.data(), now.count * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(now.vz, saved.vz.data(), now.count * sizeof(double)), 0);
  run.run(0.12, nullptr);
  EXPECT_GT(run.timeseries().back().discharged_grains, 0);
  // The same fill through the narrower outlet of the saved scene, opened at the same moment, lets
  // fewer grains out.
  Scene same = fill_scene;
  same.hopper->settle_time = 0.0;
  Simulation narrow(scenes_of(same), "cpu", threads(1));
  ByteReader again(c.simulation_state, "fill");
  narrow.continue_from(again);
  narrow.run(0.12, nullptr);
  EXPECT_LT(narrow.timeseries().back().discharged_grains, run.timeseries().back().discharged_grains);
}

}  // namespace
}  // namespace sg
