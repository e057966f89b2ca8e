// What the checkpoint tests share (tests/core/sim/test_checkpoint*.cpp,
// tests/core/backend/cuda/test_cuda_checkpoint.cpp, tests/apps/test_cli_checkpoint*.cpp): the test
// hopper they save and resume, the comparison of a resumed run with the run uninterrupted, and a CLI
// run signalled once it wrote its first checkpoint.
#pragma once

#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/sim/checkpoint.h"
#include "core/sim/simulation.h"
#include "support/cli.h"
#include "support/signal_runs.h"  // run_and_signal, for the checkpoint tests

namespace sg::test {

// The 60-grain test hopper opening at 0.05 s, fields from 0.02 s after; `replicas` adds two more of
// other seeds, outlets and grain counts. `discharge`: "recycle" or "delete".
Scene checkpoint_hopper(const std::string& discharge, bool replicas);

// The scene's replicas (the scene alone when it has none).
std::vector<Scene> scenes_of(const Scene& s);

// A recipe of this build with a made-up scene text ("# test") and flags.
CheckpointRecipe test_recipe(const std::string& run_flags);

// Every replica of `resumed` has the steps, time series, grains (bit for bit, in their order), field
// sums and stability budget of `whole`.
void expect_same_run(Simulation& resumed, Simulation& whole);

}  // namespace sg::test
