// Checkpoints of the CUDA backend (core/backend/cuda/cuda_backend_state.cu): a run on the GPU saved at
// any moment and restored into a Simulation made again from the same scenes continues to the same bits
// as the run uninterrupted (grains in their device order, time series, field sums), in float and
// double, with replicas that recycle or delete; a state of the other precision or of the CPU backend
// is refused; a new run from a saved fill keeps its grains and takes its own outlet. The tests skip,
// with the reason, without a GPU.
#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/io/byte_stream.h"
#include "core/sim/checkpoint.h"
#include "support/checkpoint_runs.h"
#include "support/gpu_skip.h"
#include "support/scene_samples.h"
#include "support/state_compare.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

using test::scenes_of;

Scene gpu_checkpoint_hopper(const std::string& discharge, bool replicas) {
  return test::checkpoint_hopper(discharge, replicas);
}

BackendOptions precision(const std::string& p) {
  BackendOptions o;
  o.precision = p;
  return o;
}

CheckpointRecipe recipe() { return test::test_recipe("backend=cuda\n"); }

std::string refusal(Simulation& sim, const std::string& state) {
  try {
    ByteReader in(state, "state");
    sim.restore_state(in);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "accepted";
}

class CudaCheckpoint : public test::TempDirTest {
 protected:
  // The run to `end` uninterrupted, against one saved at `at` and continued in a new Simulation.
  void expect_resumed_equals_uninterrupted(const Scene& scene, const std::string& p, double at, double end) {
    const std::vector<Scene> scenes = scenes_of(scene);
    Simulation whole(scenes, "cuda", precision(p));
    whole.run(end, nullptr);

    const std::string file = path("at.sgc");
    {
      Simulation first(scenes, "cuda", precision(p));
      first.run_until(at);
      write_checkpoint(file, recipe(), first, {});
    }
    Simulation resumed(scenes, "cuda", precision(p));
    restore_checkpoint(read_checkpoint(file), resumed, {});
    resumed.run(end, nullptr);

    test::expect_same_run(resumed, whole);
  }
};

TEST_F(CudaCheckpoint, ARunSavedAtAnyMomentContinuesBitForBit) {
  SKIP_WITHOUT_GPU();
  const Scene recycling = gpu_checkpoint_hopper("recycle", false);
  for (const char* p : {"float", "double"})
    for (double at : {0.0, 0.031, 0.0733}) {
      SCOPED_TRACE(std::string(p) + ", saved at t = " + std::to_string(at));
      expect_resumed_equals_uninterrupted(recycling, p, at, 0.11);
    }
}

TEST_F(CudaCheckpoint, ReplicasAndDeletedGrainsContinueBitForBit) {
  SKIP_WITHOUT_GPU();
  expect_resumed_equals_uninterrupted(gpu_checkpoint_hopper("recycle", true), "float", 0.066, 0.11);
  expect_resumed_equals_uninterrupted(gpu_checkpoint_hopper("delete", true), "float", 0.071, 0.12);
}

TEST_F(CudaCheckpoint, AStateOfAnotherPrecisionOrBackendIsRefused) {
  SKIP_WITHOUT_GPU();
  const std::vector<Scene> scenes = scenes_of(gpu_checkpoint_hopper("recycle", false));
  Simulation f(scenes, "cuda", precision("float"));
  f.run_until(0.01);
  ByteWriter out;
  f.save_state(out);
  Simulation d(scenes, "cuda", precision("double"));
  std::string why = refusal(d, out.bytes());
  EXPECT_NE(why.find("cuda-float"), std::string::npos) << why;
  Simulation cpu(scenes, "cpu", BackendOptions{});
  why = refusal(cpu, out.bytes());
  EXPECT_NE(why.find("not the state of a cpu backend"), std::string::npos) << why;
  ByteWriter cpu_state;
  cpu.save_state(cpu_state);
  why = refusal(f, cpu_state.bytes());
  EXPECT_NE(why.find("not the state of a cuda backend"), std::string::npos) << why;
}

TEST_F(CudaCheckpoint, ANewRunFromASavedFillKeepsItsGrainsAndTakesItsOwnOutlet) {
  SKIP_WITHOUT_GPU();
  const Scene fill_scene = gpu_checkpoint_hopper("recycle", false);
  Simulation fill(scenes_of(fill_scene), "cuda", precision("float"));
  fill.run_until(0.04);  // settled, the gate still shut
  ByteWriter saved_state;
  fill.save_state(saved_state);
  const ParticleState saved = copy_of(fill.replica_view(0));

  Scene wider = fill_scene;
  wider.hopper->outlet_width = 0.016;
  wider.walls[wider.outlet_wall].slot_half_width = 0.008;
  wider.hopper->settle_time = 0.0;  // opens at once
  Simulation run(scenes_of(wider), "cuda", precision("float"));
  ByteReader in(saved_state.bytes(), "fill");
  run.continue_from(in);
  EXPECT_EQ(run.steps(), fill.steps());
  EXPECT_TRUE(run.outlet_open());
  const ParticleView now = run.replica_view(0);
  ASSERT_EQ(now.count, saved.size());
  EXPECT_EQ(std::memcmp(now.x, saved.x.data(), now.count * sizeof(double)), 0);
  run.run(0.12, nullptr);
  Scene same = fill_scene;
  same.hopper->settle_time = 0.0;
  Simulation narrow(scenes_of(same), "cuda", precision("float"));
  ByteReader again(saved_state.bytes(), "fill");
  narrow.continue_from(again);
  narrow.run(0.12, nullptr);
  EXPECT_LT(narrow.timeseries().back().discharged_grains, run.timeseries().back().discharged_grains);
}

}  // namespace
}  // namespace sg
