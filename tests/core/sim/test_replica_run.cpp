// A run of several replicas (Simulation over one backend): replica r gives, to the bit, the time series,
// fields and final state of its scene run alone — through settling, the outlet opening, recycling or
// deletion — and an unstable replica stops alone while the others go on unchanged.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/scene/replicas.h"
#include "core/sim/simulation.h"
#include "support/blow_up.h"
#include "support/scene_samples.h"
#include "support/state_compare.h"

namespace sg {
namespace {

// The 60-grain test hopper, opening at 0.05 s, with fields from 0.02 s after the opening; replicas
// of other seeds, outlet widths and grain counts.
Scene replicated_hopper(const std::string& discharge) {
  std::string text = test::edited(test::kUnnamedHopper, "outlet_width = 0.012",
                                  "outlet_width = 0.012\nsettle_time = 0.05\ndischarge = \"" + discharge + "\"");
  text += "\n[flow]\nsteady_after = 0.02\n\n[statistics]\nsample_every = 0.002\n";
  text += "\n[replicas]\nseeds = [7, 8, 9]\noutlet_width = [0.012, 0.010, 0.016]\ngrain_count = [60, 50, 70]\n";
  return test::load(text);
}

void expect_replicas_equal_their_scenes_alone(const std::string& discharge) {
  const Scene base = replicated_hopper(discharge);
  const std::vector<Scene> scenes = replica_scenes(base);
  BackendOptions opt;
  opt.threads = 2;
  Simulation batch(scenes, "cpu", opt);
  ASSERT_EQ(batch.replica_count(), 3);
  const double end = 0.12;
  batch.run(end, nullptr);
  for (int r = 0; r < 3; ++r) {
    Simulation alone(scenes[r], "cpu", opt);
    alone.run(end, nullptr);
    SCOPED_TRACE("replica " + std::to_string(r) + ", " + discharge);
    EXPECT_EQ(batch.failure(r), nullptr);
    EXPECT_GT(alone.timeseries().back().discharged_grains, 0) << "the outlet let grains through";
    test::expect_same_series(batch.timeseries(r), alone.timeseries(), r);
    test::expect_same_bits(batch.replica_view(r), alone.backend().host_view(), r);
    ASSERT_NE(batch.fields(r), nullptr);
    ASSERT_GT(alone.fields()->snapshots(), 0u);
    EXPECT_EQ(batch.fields(r)->snapshots(), alone.fields()->snapshots());
    EXPECT_EQ(batch.fields(r)->sums(), alone.fields()->sums()) << "the fields, to the bit";
    EXPECT_EQ(batch.health(r).last_energy(), alone.health().last_energy());
  }
  // The replicas did differ: other outlets and fills give other discharges.
  EXPECT_NE(batch.timeseries(0).back().discharged_grains, batch.timeseries(2).back().discharged_grains);
}

TEST(ReplicaRun, EachReplicaGivesItsSceneAloneToTheBitWhileRecycling) {
  expect_replicas_equal_their_scenes_alone("recycle");
}

TEST(ReplicaRun, EachReplicaGivesItsSceneAloneToTheBitWhileDeleting) {
  expect_replicas_equal_their_scenes_alone("delete");
}

// test::column (20 grains above a floor) at dt = 0.1 T_R for 0.01 s, checked every step.
Scene column() {
  Scene s = test::column(20, 0.1);
  s.end_time = 0.01;
  s.stability.check_every = s.dt;
  return s;
}

TEST(ReplicaRun, AnUnstableReplicaStopsAloneAndTheOthersGoOnUnchanged) {
  // Replica 1's lowest grain is fired into the floor at 20 m/s: it sinks in by more than a quarter of
  // its radius (Hertz: ~0.7 mm of 2 mm), which the overlap check stops.
  std::vector<Scene> scenes(3, column());
  scenes[1].grains[0].velocity = {0, 0, -20.0};
  scenes[2].grains[5].velocity = {0.1, 0, 0};  // replica 2 differs from replica 0 too
  Simulation batch(scenes, "cpu", BackendOptions{});
  batch.run(scenes[0].end_time, nullptr);
  EXPECT_EQ(batch.steps(), static_cast<std::uint64_t>(std::llround(scenes[0].end_time / scenes[0].dt)))
      << "the run went on to its end";
  const ReplicaFailure* f = batch.failure(1);
  ASSERT_NE(f, nullptr) << "replica 1 was not stopped";
  EXPECT_EQ(f->report.issue, HealthIssue::WallOverlap);
  EXPECT_EQ(f->report.grain_id, 0);
  EXPECT_EQ(f->report.step, f->last_good_step + 1) << "checked every step";
  EXPECT_EQ(batch.backend().replica_first(2) - batch.backend().replica_first(1), 0u) << "its grains left the run";
  // Its last good state is kept, and it passes every check.
  const ParticleView good = batch.replica_view(1);
  ASSERT_EQ(good.count, 20u);
  EXPECT_TRUE(scan_health(good, NeighborList{}, batch.health(1).limits(), 1).ok());
  EXPECT_EQ(batch.timeseries(1).back().time <= f->report.time, true) << "its records end at the failure";
  for (int r : {0, 2}) {
    EXPECT_EQ(batch.failure(r), nullptr);
    Simulation alone(scenes[r], "cpu", BackendOptions{});
    alone.run(scenes[r].end_time, nullptr);
    test::expect_same_bits(batch.replica_view(r), alone.backend().host_view(), r);
    test::expect_same_series(batch.timeseries(r), alone.timeseries(), r);
  }
  // Alone, replica 1 stops the run with the same report.
  Simulation bad(scenes[1], "cpu", BackendOptions{});
  try {
    bad.run(scenes[1].end_time, nullptr);
    FAIL() << "replica 1 alone did not stop";
  } catch (const InstabilityError& e) {
    EXPECT_EQ(e.report().step, f->report.step);
    EXPECT_EQ(e.last_good_step(), f->last_good_step);
  }
}

TEST(ReplicaRun, ReplicasThatCannotShareAClockAreRefusedByIndex) {
  std::vector<Scene> scenes(3, column());
  scenes[2].end_time = 0.02;
  try {
    Simulation sim(scenes, "cpu", BackendOptions{});
    FAIL() << "replicas of different end times were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replica 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sg
