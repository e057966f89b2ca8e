// core/scene/run_limits.h: a scene whose run would exhaust memory, never end or flood the disk is
// refused before anything is allocated, with the estimate in the message; so is a fill lattice that
// would overflow (it used to put every grain in one column).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/scene/run_limits.h"
#include "core/scene/time_step.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using test::edited;
using test::kNamedHopper;
using test::line_of;
using test::rejected;

std::string problems_of(const Scene& s, double grains) {
  std::string all;
  for (const std::string& p :
       run_size_problems(s, compute_time_step(s), grains, run_memory_bytes(grains, s.walls.size())))
    all += p + "\n";
  return all;
}

TEST(RunLimits, AFillLatticeTooWideForItsGrainsIsRefusedNotOverflowed) {
  std::string text = edited(kNamedHopper, "width = 0.04", "width = 10000");
  text = edited(text, "thickness = 0.012", "thickness = 2e-7");
  text = edited(text, "diameter = 0.004", "diameter = 1e-7");
  EXPECT_TRUE(rejected(text, line_of(text, "width = 10000"), "hopper.width",
                       {"sites per layer", "more than 1e+07", "narrow the hopper or take larger grains"}));
}

TEST(RunLimits, ARunThatWouldNotEndOrTakeNoStepIsRefused) {
  const Scene endless = test::load(edited(kNamedHopper, "dt_fraction = 0.1", "dt_fraction = 1e-12"));
  const std::string p = problems_of(endless, 60);
  EXPECT_NE(p.find("scene.toml: time: end_time / dt = 0.5 s / "), std::string::npos) << p;
  EXPECT_NE(p.find("more than 1e+11: the run would not end"), std::string::npos) << p;
  Scene instant = test::load(kNamedHopper);
  instant.end_time = 1e-300;
  EXPECT_NE(problems_of(instant, 60).find("shorter than one time step"), std::string::npos);
  EXPECT_EQ(problems_of(test::load(kNamedHopper), 60), "");
}

TEST(RunLimits, SnapshotsEveryStepOrByTheMillionAreRefused) {
  Scene s = test::load(kNamedHopper);
  s.snapshot_every = 1e-9;
  EXPECT_NE(problems_of(s, 60).find("output.snapshot_every: 1e-09 s is shorter than a time step"), std::string::npos);
  s.end_time = 100;
  s.snapshot_every = 1e-4;
  const std::string p = problems_of(s, 60);
  EXPECT_NE(p.find("gives 1e+06 snapshots over 100 s (about 12 GB), more than 1e+05"), std::string::npos) << p;
}

TEST(RunLimits, MoreGrainsThanTheMachinesFreeMemoryHoldsAreRefused) {
  if (available_memory_bytes() <= 0) GTEST_SKIP() << "no /proc/meminfo here";
  const std::string p = problems_of(test::load(kNamedHopper), 1e13);
  EXPECT_NE(p.find("1e+13 grains need about "), std::string::npos) << p;
  EXPECT_NE(p.find("GiB free: lower grains.count"), std::string::npos) << p;
}

TEST(RunLimits, CheckpointCadenceIsANumberAWallClockTimeOrOff) {
  const std::string base = edited(kNamedHopper, "end_time = 0.5", "end_time = 0.5\n\n[output]\ncheckpoint_every = X");
  auto with = [&base](const std::string& v) { return edited(base, "checkpoint_every = X", "checkpoint_every = " + v); };
  EXPECT_EQ(test::load(with("0.05")).checkpoint_every.simulated, 0.05);
  EXPECT_EQ(test::load(with("\"5 min\"")).checkpoint_every.wall, 300);
  EXPECT_TRUE(test::load(with("\"off\"")).checkpoint_every.never());
  EXPECT_EQ(test::load(kNamedHopper).checkpoint_every.wall, 300);  // the default
  const std::string bad = with("\"5 parsecs\"");
  EXPECT_TRUE(rejected(bad, line_of(bad, "parsecs"), "output.checkpoint_every",
                       {"\"5 parsecs\": give simulated seconds (0.05), a wall-clock time"}));
  const std::string negative = with("-1");
  EXPECT_TRUE(rejected(negative, line_of(negative, "= -1"), "output.checkpoint_every", {"\"-1\""}));
  const std::string empty = with("\"\"");
  EXPECT_TRUE(rejected(empty, line_of(empty, "= \"\""), "output.checkpoint_every", {"\"\": give simulated seconds"}));
}

}  // namespace
}  // namespace sg
