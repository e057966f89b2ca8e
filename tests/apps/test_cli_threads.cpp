// A run given no --threads follows the machine's load (core/sim/thread_tuner.h): beside a CPU hog on
// every core it ends on one thread, as fast as one thread would be (its waiting threads no longer
// fight the hogs for the cores); a run given --threads keeps that count and says nothing of tuning.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "support/cli.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

std::string run_flags(const std::string& out) {
  return "run " + test::source_dir() + "/tests/data/scenes/small_hopper.toml --backend cpu --time 0.3 --no-snapshots" +
         " --out " + out;
}

class CliThreads : public test::TempDirTest {};

TEST_F(CliThreads, BesideAHogOnEveryCoreARunGivenNoThreadCountEndsOnOneThread) {
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores < 2) GTEST_SKIP() << "one core: there is no thread count to choose";
  const std::string out = path("beside_hogs");
  // `yes` on every core for as long as the run lasts; killed whatever the run's end.
  const test::CliResult r = test::run_shell("pids=; for i in $(seq " + std::to_string(cores) +
                                            "); do yes > /dev/null & pids=\"$pids $!\"; done; " + test::cli_path() +
                                            " " + run_flags(out) + "; rc=$?; kill $pids; exit $rc");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(cores) + " threads (fewer while other processes hold cores)"),
            std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  ASSERT_TRUE(j.contains("threads_tuned")) << j.dump(1);
  EXPECT_EQ(j["threads"], cores);
  EXPECT_EQ(j["threads_tuned"]["final"], 1) << j.dump(1);
  EXPECT_GE(j["threads_tuned"]["changes"], 1);
}

TEST_F(CliThreads, AGivenThreadCountIsKept) {
  const std::string out = path("given");
  const test::CliResult r = test::run_sandglass(run_flags(out) + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("fewer while"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(j["threads"], 2);
  EXPECT_FALSE(j.contains("threads_tuned"));
}

}  // namespace
}  // namespace sg
