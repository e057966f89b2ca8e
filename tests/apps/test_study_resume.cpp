// `sandglass study` and `sandglass sweep` stopped as a user or a scheduler stops them — SIGKILL, or
// SIGINT, SIGTERM and SIGHUP, which checkpoint and stop cleanly — and resumed with --resume DIR: the files
// of the command uninterrupted, byte for byte (CPU backend; any thread count).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"
#include "support/signal_runs.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

// The exit status a shell reports for `signal` ("-9", "-INT", ...): 128 + its number.
std::string exit_of(const std::string& signal) {
  if (signal == "-9") return "exit=137";
  if (signal == "-INT") return "exit=130";
  if (signal == "-TERM") return "exit=143";
  return "exit=129";  // -HUP
}

// 2 outlets × 2 seeds (1.5 d and 2 d: 600 grains in all) of the study's test hopper opening at 0.1 s,
// its fields from 0.05 s later; a checkpoint every 0.02 s simulated. Under a second on one core.
class StudyResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::fresh_temp_dir("study_resume");
    fs::create_directories(dir_);
    std::ofstream(dir_ + "/hopper.toml") << test::early_study_hopper();
    whole_ = test::run_sandglass(args(dir_ + "/whole"));
  }
  // A failure in SetUpTestSuite would skip the tests: each checks the uninterrupted study instead.
  void SetUp() override { ASSERT_EQ(whole_.code, 0) << whole_.output; }
  // One thread: OpenMP's waiting threads would slow a machine running other tests many times over.
  static std::string args(const std::string& out) {
    return "study " + dir_ +
           "/hopper.toml --outlet 1.5d,2d --seeds 2 --time 0.2 --backend cpu --checkpoint-every "
           "0.02 --threads 1 --out " +
           out;
  }
  static std::string dir_;
  static test::CliResult whole_;
};
std::string StudyResume::dir_;
test::CliResult StudyResume::whole_{-1, {}};

TEST_F(StudyResume, AStudyKilledOrStoppedAndResumedWritesTheUninterruptedFiles) {
  const std::string whole = dir_ + "/whole";
  for (const std::string signal : {"-9", "-INT", "-TERM", "-HUP"}) {
    const std::string out = dir_ + "/stopped" + signal;
    const test::CliResult k = test::run_and_signal(args(out), out, 0.0, signal);
    ASSERT_NE(k.output.find(exit_of(signal)), std::string::npos) << signal << ": " << k.output;
    ASSERT_TRUE(fs::exists(out + "/checkpoint.sgc")) << k.output;
    if (signal != "-9") {
      EXPECT_NE(k.output.find("continue with: sandglass study --resume " + out), std::string::npos) << k.output;
      const std::string rows = test::read_text(out + "/replicas.csv");
      EXPECT_NE(rows.find(",interrupted,"), std::string::npos) << rows;
      EXPECT_FALSE(fs::exists(out + "/study.csv")) << "a study stopped early has no statistics yet";
    }
    const test::CliResult resumed = test::run_sandglass("study --resume " + out + " --threads 1");
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("resumed      from " + out + "/checkpoint.sgc at t = "), std::string::npos)
        << resumed.output;
    for (const char* f : {"study.csv", "profiles.csv", "centerline.csv", "replicas.csv", "outlet_2d/arch_band.csv",
                          "outlet_1.5d/seed_2/timeseries.csv", "outlet_2d/seed_1/particles_final.csv"}) {
      const std::string a = test::read_text(whole + "/" + f);
      EXPECT_FALSE(a.empty()) << f;
      EXPECT_TRUE(a == test::read_text(out + "/" + f)) << signal << ": " << f << " differs";
    }
  }
}

TEST_F(StudyResume, AResumedStudyRefusesFlagsThatWouldChangeIt) {
  const std::string whole = dir_ + "/whole";
  for (const std::string& flag :
       std::vector<std::string>{"--outlet 5d", "--seeds 3", "--time 1", "--backend cpu", "--overwrite",
                                "--out " + dir_ + "/x", "--profile-heights 0,1"}) {
    const test::CliResult r = test::run_sandglass("study --resume " + whole + " " + flag);
    EXPECT_EQ(r.code, 1) << flag << ": " << r.output;
    EXPECT_NE(r.output.find(flag.substr(0, flag.find(' ')) + ": --resume continues the study as it was started"),
              std::string::npos)
        << r.output;
  }
  // A run's checkpoint is not a study's, nor a study's a sweep's.
  const std::string run = dir_ + "/run";
  ASSERT_EQ(
      test::run_sandglass("run " + dir_ + "/hopper.toml --backend cpu --time 0.01 --no-snapshots --out " + run).code,
      0);
  test::CliResult r = test::run_sandglass("study --resume " + run);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("is the checkpoint of a run; continue it with sandglass run --resume " + run),
            std::string::npos)
      << r.output;
  r = test::run_sandglass("sweep --resume " + whole);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("is the checkpoint of a study; continue it with sandglass study --resume"), std::string::npos)
      << r.output;
  // A finished study resumes to the same files.
  const std::string before = test::read_text(whole + "/study.csv");
  r = test::run_sandglass("study --resume " + whole);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test::read_text(whole + "/study.csv"), before);
}

// 3 outlets of the 500-grain hopper (opens at 0.15 s), one run after the other: about 2 s on one core.
std::string sweep_args(const std::string& out) {
  return "sweep " + test::source_dir() +
         "/tests/data/scenes/small_hopper.toml --outlet 4d,5d,6d --time 0.3 "
         "--backend cpu --checkpoint-every 0.02 --threads 1 --out " +
         out;
}

TEST(SweepResume, ASweepKilledOrStoppedAndResumedWritesTheUninterruptedFiles) {
  const std::string dir = test::fresh_temp_dir("sweep_resume");
  const std::string whole = dir + "/whole";
  const test::CliResult r = test::run_sandglass(sweep_args(whole));
  ASSERT_EQ(r.code, 0) << r.output;
  // Another sweep over other outlets into its folder is refused before its first run.
  const std::string fit = test::read_text(whole + "/beverloo.json");
  const test::CliResult again = test::run_sandglass("sweep " + test::source_dir() +
                                                    "/tests/data/scenes/small_hopper.toml --outlet 4d,6d,7d --time 0.3 "
                                                    "--backend cpu --out " +
                                                    whole);
  EXPECT_EQ(again.code, 1) << again.output;
  EXPECT_NE(again.output.find("holds the outputs of an earlier sweep (beverloo.csv, beverloo.json, checkpoint.sgc, "
                              "outlet_4d, outlet_5d, outlet_6d, ...)"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(again.output.find("sweep: D0"), std::string::npos) << again.output;
  EXPECT_EQ(test::read_text(whole + "/beverloo.json"), fit);
  // Stopped in the first outlet and, with the delay, in a later one (SIGHUP takes SIGTERM's path: the
  // study's test sends it).
  const struct {
    std::string signal;
    double delay;
  } cases[] = {{"-9", 0.0}, {"-INT", 0.8}, {"-TERM", 0.0}};
  for (const auto& c : cases) {
    const std::string out = dir + "/stopped" + c.signal;
    const test::CliResult k = test::run_and_signal(sweep_args(out), out, c.delay, c.signal);
    ASSERT_NE(k.output.find(exit_of(c.signal)), std::string::npos) << c.signal << ": " << k.output;
    if (c.signal != "-9")
      EXPECT_NE(k.output.find("continue with: sandglass sweep --resume " + out), std::string::npos) << k.output;
    const test::CliResult resumed = test::run_sandglass("sweep --resume " + out + " --threads 1");
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    for (const char* f :
         {"sweep.csv", "beverloo.csv", "beverloo.json", "outlet_5d/timeseries.csv", "outlet_6d/particles_final.csv"}) {
      const std::string a = test::read_text(whole + "/" + f);
      EXPECT_FALSE(a.empty()) << f;
      EXPECT_TRUE(a == test::read_text(out + "/" + f)) << c.signal << ": " << f << " differs";
    }
  }
}

}  // namespace
}  // namespace sg
