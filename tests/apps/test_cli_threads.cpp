// A run given no --threads follows the machine's load (core/sim/thread_tuner.h): beside a CPU hog on
// every core it is not much slower than one thread beside the same hogs (waiting threads that fight
// the hogs for the cores made two threads 2.5x slower than one, docs/benchmarks.md), whichever count it
// ends on; a run given --threads keeps that count and says nothing of tuning. Which count wins beside
// the hogs depends on the machine's scheduler, so the test asserts the time, not the count; the
// tuner's choices are tested from made-up timings in tests/core/sim/test_thread_tuner.cpp.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "support/cli.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

std::string threads_run_flags(const std::string& out) {
  return "run " + test::source_dir() + "/tests/data/scenes/small_hopper.toml --backend cpu --time 0.3 --no-snapshots" +
         " --out " + out;
}

class CliThreads : public test::TempDirTest {};

// The run's step time (summary.json step_seconds) beside a `yes` on every core, killed whatever the
// run's end.
double step_seconds_beside_hogs(unsigned cores, const std::string& out, const std::string& flags,
                                nlohmann::json& summary) {
  const test::CliResult r = test::run_shell("pids=; for i in $(seq " + std::to_string(cores) +
                                            "); do yes > /dev/null & pids=\"$pids $!\"; done; " + test::cli_path() +
                                            " " + threads_run_flags(out) + flags + "; rc=$?; kill $pids; exit $rc");
  EXPECT_EQ(r.code, 0) << r.output;
  if (r.code != 0) return 0;
  EXPECT_EQ(flags.empty(), r.output.find(std::to_string(cores) + " threads (fewer while other processes hold cores)") !=
                               std::string::npos)
      << r.output;
  summary = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  return summary["step_seconds"].get<double>();
}

TEST_F(CliThreads, BesideAHogOnEveryCoreARunGivenNoThreadCountIsNotMuchSlowerThanOneThread) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores < 2) GTEST_SKIP() << "one core: there is no thread count to choose";
  nlohmann::json one, tuned;
  const double one_s = step_seconds_beside_hogs(cores, path("one"), " --threads 1", one);
  const double tuned_s = step_seconds_beside_hogs(cores, path("tuned"), "", tuned);
  ASSERT_GT(one_s, 0);
  ASSERT_TRUE(tuned.contains("threads_tuned")) << tuned.dump(1);
  EXPECT_EQ(tuned["threads"], cores);
  EXPECT_GE(tuned["threads_tuned"]["probes"], 1) << tuned.dump(1);
  // Untuned, two threads took 2.5x one thread's time beside two hogs on 2 cores; tuned, 0.9 to 1.5x
  // here (what its first slice and its probes cost, and the scatter of one run against another).
  EXPECT_LT(tuned_s, 2.0 * one_s) << "tuned " << tuned_s << " s, one thread " << one_s << " s\n" << tuned.dump(1);
}

TEST_F(CliThreads, AGivenThreadCountIsKept) {
  const std::string out = path("given");
  const test::CliResult r = test::run_sandglass(threads_run_flags(out) + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("fewer while"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(j["threads"], 2);
  EXPECT_FALSE(j.contains("threads_tuned"));
}

}  // namespace
}  // namespace sg
