#include <gtest/gtest.h>

#include "gui/simulation_runner.h"
#include "support/scene_samples.h"

namespace sg::gui {

namespace {

// The 60-grain hopper of the scene tests (settle_time: the default 0.4 s, so the outlet starts closed).
Scene tiny_hopper() { return test::load(test::kNamedHopper); }

SimulationRunner make_runner() {
  BackendOptions o;
  o.threads = 1;
  return SimulationRunner(tiny_hopper(), "cpu", o);
}

}  // namespace

TEST(SimulationRunner, NothingHappensUntilACommandIsApplied) {
  SimulationRunner r = make_runner();
  EXPECT_EQ(r.advance_frame(), 0u);
  r.push(Play{});
  EXPECT_EQ(r.simulation().steps(), 0u);  // queued, not applied
  EXPECT_EQ(r.advance_frame(), 10u);      // the default steps per frame
  EXPECT_TRUE(r.playing());
}

TEST(SimulationRunner, RunStepsSpreadsOverFramesThenPauses) {
  SimulationRunner r = make_runner();
  r.push(SetStepsPerFrame{4});
  r.push(RunSteps{10});
  EXPECT_EQ(r.advance_frame(), 4u);
  EXPECT_EQ(r.owed_steps(), 6u);
  EXPECT_EQ(r.advance_frame(), 4u);
  EXPECT_EQ(r.advance_frame(), 2u);
  EXPECT_EQ(r.advance_frame(), 0u);
  EXPECT_EQ(r.simulation().steps(), 10u);
  EXPECT_FALSE(r.busy());
}

TEST(SimulationRunner, CommandsApplyInOrderBetweenSteps) {
  SimulationRunner r = make_runner();
  // Pause after RunSteps in the same frame drops the owed steps: order matters.
  r.push(RunSteps{5});
  r.push(Pause{});
  EXPECT_EQ(r.advance_frame(), 0u);
  r.push(Pause{});
  r.push(RunSteps{5});
  EXPECT_EQ(r.advance_frame(), 5u);
}

TEST(SimulationRunner, OutletAndRecyclingCommandsReachTheSimulation) {
  SimulationRunner r = make_runner();
  EXPECT_FALSE(r.simulation().outlet_open());
  EXPECT_TRUE(r.simulation().recycling());
  r.push(SetOutletOpen{true});
  r.push(SetRecycling{false});
  r.advance_frame();
  EXPECT_TRUE(r.simulation().outlet_open());
  EXPECT_FALSE(r.simulation().recycling());
  // A switch of the run, not of the scene the simulation holds.
  EXPECT_EQ(r.simulation().scene().hopper->discharge, HopperSpec::Discharge::Recycle);
  EXPECT_GE(r.simulation().outlet_open_time(), 0.0);
  // Closed by hand, the outlet stays closed past the scene's settle time.
  r.push(SetOutletOpen{false});
  r.push(SetStepsPerFrame{kMaxStepsPerFrame});
  r.push(RunSteps{std::uint64_t(0.45 / r.simulation().scene().dt)});
  r.advance_frame();
  EXPECT_GT(r.time(), r.simulation().scene().hopper->settle_time);
  EXPECT_FALSE(r.simulation().outlet_open());
  // Reset starts the scene again: recycling on, as the scene says.
  r.push(Reset{});
  r.advance_frame();
  EXPECT_TRUE(r.simulation().recycling());
}

TEST(SimulationRunner, RefusedCommandsLeaveTheRunAsItWasAndSayWhy) {
  SimulationRunner r = make_runner();
  r.push(SetStepsPerFrame{0});
  r.advance_frame();
  EXPECT_EQ(r.steps_per_frame(), 10);
  EXPECT_NE(r.last_error().find("steps per frame = 0: must be in [1, 100000]"), std::string::npos) << r.last_error();
}

TEST(SimulationRunner, ResetAndRestartStartAgainFromTimeZero) {
  SimulationRunner r = make_runner();
  r.push(RunSteps{20});
  r.push(SetStepsPerFrame{20});
  r.advance_frame();
  const int generation = r.generation();
  r.push(Reset{});
  r.advance_frame();
  EXPECT_EQ(r.simulation().steps(), 0u);
  EXPECT_EQ(r.generation(), generation + 1);
  Scene wider = test::load(test::edited(test::kNamedHopper, "count = 60", "count = 30"));
  r.push(Restart{wider});
  r.advance_frame();
  EXPECT_EQ(r.simulation().backend().grain_count(), 30u);
  EXPECT_EQ(r.scene().hopper->grain_count, 30);
  EXPECT_EQ(r.generation(), generation + 2);
}

}  // namespace sg::gui
