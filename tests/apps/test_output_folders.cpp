// One output folder, one command's files: `study` and `sweep` take the folder lock that `run` takes and,
// like it, refuse a folder holding any command's outputs (naming them and the command) unless
// --overwrite, which clears every command's outputs and nothing else.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

class OutputFolders : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream(path("hopper.toml")) << test::early_study_hopper();
  }
  // Just past the outlet's opening (0.1 s) and the fields' start (0.05 s later).
  std::string study(const std::string& outlets, const std::string& out) const {
    return "study " + path("hopper.toml") + " --outlet " + outlets +
           " --seeds 1 --time 0.16 --backend cpu --threads 1 " + "--out " + out;
  }
  std::string run(const std::string& out) const {
    return "run " + path("hopper.toml") + " --backend cpu --threads 1 --time 0.16 --no-snapshots --out " + out;
  }
};

TEST_F(OutputFolders, AStudyRefusesARunsOrAnotherStudysFolderUnlessOverwrite) {
  const std::string ran = path("ran");
  ASSERT_EQ(test::run_sandglass(run(ran)).code, 0);
  const std::string centerline = test::read_text(ran + "/centerline.csv");
  ASSERT_FALSE(centerline.empty());
  test::CliResult r = test::run_sandglass(study("3d", ran));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of an earlier run (arch.csv, centerline.csv, checkpoint.sgc"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("give --overwrite to clear them first, sandglass run --resume " + ran), std::string::npos)
      << r.output;
  EXPECT_EQ(test::read_text(ran + "/centerline.csv"), centerline) << "the run's file is kept";

  const std::string studied = path("studied");
  ASSERT_EQ(test::run_sandglass(study("3d,4d", studied)).code, 0);
  std::ofstream(studied + "/notes.txt") << "the user's own";
  r = test::run_sandglass(study("3.5d", studied));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of an earlier study (centerline.csv, checkpoint.sgc, outlet_3d, "
                          "outlet_4d, profiles.csv, replicas.csv, ...): give --overwrite to clear them first, "
                          "--resume " +
                          studied + " to continue that study"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(studied + "/outlet_3.5d"));
  r = test::run_sandglass(study("3.5d", studied) + " --overwrite");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(studied + "/outlet_3d")) << "the earlier study's outlets are cleared";
  EXPECT_FALSE(fs::exists(studied + "/outlet_4d"));
  EXPECT_TRUE(fs::exists(studied + "/outlet_3.5d/seed_1/summary.json"));
  EXPECT_EQ(test::read_text(studied + "/notes.txt"), "the user's own");

  // A run with --overwrite in a study's folder clears the study's files too.
  r = test::run_sandglass(run(studied));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of an earlier study ("), std::string::npos) << r.output;
  r = test::run_sandglass(run(studied) + " --overwrite");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"study.csv", "study.json", "study.md", "profiles.csv", "replicas.csv", "outlet_3.5d"})
    EXPECT_FALSE(fs::exists(studied + "/" + f)) << f;
  EXPECT_TRUE(fs::exists(studied + "/summary.json"));
  EXPECT_EQ(test::read_text(studied + "/notes.txt"), "the user's own");
}

TEST_F(OutputFolders, ASecondStudyIntoAFolderInUseIsRefused) {
  const std::string out = path("busy");
  const std::string longer =
      "study " + path("hopper.toml") +
      " --outlet 3d --seeds 2 --time 5 --backend cpu --threads 1 --checkpoint-every 0.01 --out " + out;
  const test::CliResult r = test::run_shell("(" + test::cli_path() + " " + longer +
                                            " > /dev/null 2>&1 & pid=$!; for i in $(seq 1 2000); do [ -f " + out +
                                            "/checkpoint.sgc ] && break; sleep 0.005; done; " + test::cli_path() + " " +
                                            study("4d", out) + "; echo exit=$?; kill -9 $pid)");
  EXPECT_NE(r.output.find("exit=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the output folder " + out + " is in use by another run (process "), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out + "/outlet_4d"));
}

TEST_F(OutputFolders, ASweepRefusesAnEarlierSweepsFolderUnlessOverwrite) {
  // Three outlets of the study's hopper, the first only just open: a sweep's files, as fast as they come.
  const std::string out = path("swept");
  fs::create_directories(out + "/outlet_4d");
  std::ofstream(out + "/sweep.csv") << "an earlier sweep's table\n";
  std::ofstream(out + "/beverloo.json") << "{}\n";
  std::ofstream(out + "/outlet_4d/summary.json") << "{}\n";
  const std::string sweep = "sweep " + path("hopper.toml") +
                            " --outlet 2d,2.5d,3d --time 0.01 --backend cpu --threads 1 --out " + out;
  test::CliResult r = test::run_sandglass(sweep);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of an earlier sweep (beverloo.json, outlet_4d, sweep.csv): give "
                          "--overwrite to clear them first, --resume " +
                          out + " to continue that sweep"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(test::read_text(out + "/sweep.csv"), "an earlier sweep's table\n");
  // With --overwrite the earlier files go before the first run (which then fails: 0.01 s has no flow).
  r = test::run_sandglass(sweep + " --overwrite");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("no steady flow rate"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out + "/sweep.csv"));
  EXPECT_FALSE(fs::exists(out + "/beverloo.json"));
  EXPECT_FALSE(fs::exists(out + "/outlet_4d"));
  // A study's folder is refused by a sweep, naming the study.
  const std::string studied = path("studied");
  ASSERT_EQ(test::run_sandglass(study("3d", studied)).code, 0);
  r = test::run_sandglass("sweep " + path("hopper.toml") + " --outlet 2d,2.5d,3d --backend cpu --threads 1 --out " +
                          studied);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("holds the outputs of an earlier study ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sandglass study --resume " + studied + " to continue that study"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace sg
