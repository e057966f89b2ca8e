// The thread tuner (core/sim/thread_tuner.h) from made-up slice timings: it keeps all threads while
// they are fastest, drops to fewer when other processes hold the cores (a probe at once when a slice
// turns much slower, or at its periodic probe), comes back when the cores are free again, and does
// not switch on noise within its margin.
#include <gtest/gtest.h>

#include "core/sim/thread_tuner.h"

namespace sg {
namespace {

// One slice at `threads` with the per-step cost `cost`: what Simulation::run reports to the tuner.
int slice(ThreadTuner& t, double cost_per_step) { return t.after_slice(1000, 1000 * cost_per_step); }

TEST(ThreadTuner, KeepsAllThreadsWhileTheyAreFastest) {
  ThreadTuner t(4);
  int n = t.threads();
  EXPECT_EQ(n, 4);
  for (int k = 0; k < 200; ++k) n = slice(t, 1e-4 * 4.0 / n);  // perfect scaling
  EXPECT_EQ(t.threads(), 4);
  EXPECT_EQ(t.changes(), 0);
  EXPECT_GT(t.probes(), 0);
  // Probes that lose are made rarer: at most one in kProbeEvery after the first few.
  EXPECT_LT(t.probes(), 200 / ThreadTuner::kProbeEvery);
}

TEST(ThreadTuner, DropsToOneThreadWhenTheCoresAreTakenAndComesBack) {
  ThreadTuner t(2);
  bool loaded = false;
  // Idle: 2 threads twice as fast. Loaded (a hog on each core): 2 threads 2.5 times slower than 1.
  auto cost = [&loaded](int n) { return loaded ? (n == 2 ? 2.5e-4 : 1e-4) : (n == 2 ? 0.5e-4 : 1e-4); };
  int n = t.threads();
  for (int k = 0; k < 20; ++k) n = slice(t, cost(n));
  EXPECT_EQ(t.threads(), 2);
  loaded = true;
  int slices_to_drop = 0;
  while (t.threads() == 2 && slices_to_drop < 50) n = slice(t, cost(n)), ++slices_to_drop;
  EXPECT_EQ(t.threads(), 1);
  EXPECT_LE(slices_to_drop, 3);  // the slow slice probes at once
  for (int k = 0; k < 100; ++k) n = slice(t, cost(n));
  EXPECT_EQ(t.threads(), 1) << "it went back to 2 threads under load";
  loaded = false;
  int slices_to_return = 0;
  while (t.threads() == 1 && slices_to_return < 200) n = slice(t, cost(n)), ++slices_to_return;
  EXPECT_EQ(t.threads(), 2);
  EXPECT_LE(slices_to_return, 8 * ThreadTuner::kProbeEvery + 2);
}

TEST(ThreadTuner, DoesNotSwitchOnNoiseWithinItsMargin) {
  ThreadTuner t(8);
  int n = t.threads();
  // 4 threads 5 % faster than 8: within the margin, no switch.
  for (int k = 0; k < 300; ++k) n = slice(t, n == 4 ? 0.95e-4 : 1e-4);
  EXPECT_EQ(t.threads(), 8);
  EXPECT_EQ(t.changes(), 0);
}

TEST(ThreadTuner, ShortSlicesAndOneThreadAreNotJudged) {
  ThreadTuner one(1);
  EXPECT_EQ(slice(one, 1.0), 1);
  EXPECT_EQ(one.probes(), 0);
  ThreadTuner t(2);
  // Slices too short are judged together: 50 of 10 steps at a hundredth of the minimum time are one.
  for (int k = 0; k < 50; ++k) EXPECT_EQ(t.after_slice(10, ThreadTuner::kMinSeconds / 100), 2);
  EXPECT_EQ(t.probes(), 0);
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

// A run that starts beside busy cores: its first short slice is slow enough to measure on its own, so
// it is judged at once and the other count probed next, not after many more such slices.
TEST(ThreadTuner, AFewStepsThatTookLongAreJudgedAtOnce) {
  ThreadTuner t(2);
  EXPECT_EQ(t.after_slice(ThreadTuner::kShortSliceSteps, 4 * ThreadTuner::kLongSeconds), 1);
  EXPECT_EQ(t.probes(), 1);
  // The same few steps in less than kLongSeconds (and under kMinSteps) wait for more.
  ThreadTuner quick(2);
  EXPECT_EQ(quick.after_slice(ThreadTuner::kShortSliceSteps, 0.5 * ThreadTuner::kLongSeconds), 2);
  EXPECT_EQ(quick.probes(), 0);
}

}  // namespace
}  // namespace sg
