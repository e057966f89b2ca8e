// tools/plot_statistics.py on the outputs of a short real sweep (three outlets of the small hopper, each
// a run folder too): every PNG exists and decodes (stb_image) to the size the script states, the titles
// name the scene (not a folder), each run's discharge plot gives its measured rate, no temporary file is
// left, and missing or broken inputs get a clear error naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "support/cli.h"
#include "support/paths.h"
#include "support/plot_check.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

class PlotStatistics : public ::testing::Test {
 protected:
  // One sweep for the whole suite (it is the slow part): 3 outlets × 0.6 s of 500 grains.
  static void SetUpTestSuite() {
    // A folder of this process's own: ctest runs each test of the suite as a process, in parallel.
    sweep_ = new std::string(test::fresh_temp_dir("plot_sweep_" + std::to_string(getpid())));
    const test::CliResult r = test::run_sandglass("sweep " + test::source_dir() +
                                                  "/tests/data/scenes/small_hopper.toml --outlet 4d,5d,6d " +
                                                  "--time 0.6 --backend cpu --threads 2 --out " + *sweep_);
    sweep_ok_ = r.code == 0;
    if (!sweep_ok_) std::fprintf(stderr, "sweep failed:\n%s\n", r.output.c_str());
  }
  static void TearDownTestSuite() {
    delete sweep_;
    sweep_ = nullptr;
  }
  void SetUp() override {
    if (const std::string why = test::cannot_plot(); !why.empty()) GTEST_SKIP() << why;
    ASSERT_TRUE(sweep_ok_) << "the sweep that provides the inputs failed";
  }
  static std::string* sweep_;
  static bool sweep_ok_;
};
std::string* PlotStatistics::sweep_ = nullptr;
bool PlotStatistics::sweep_ok_ = false;

TEST_F(PlotStatistics, SweepAndRunPlotsDecodeToTheirStatedSize) {
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " --legends " + *sweep_);
  ASSERT_EQ(r.code, 0) << r.output;
  const struct {
    std::string file;
    int w, h;
  } expected[] = {{"beverloo.png", 1200, 900},
                  {"arch_heights.png", 900, 600},
                  {"outlet_4d/fields.png", 1800, 640},
                  {"outlet_4d/centerline.png", 1200, 600},
                  {"outlet_6d/fields.png", 1800, 640},
                  {"outlet_6d/centerline.png", 1200, 600},
                  {"outlet_4d/discharge.png", 1100, 800},
                  {"outlet_6d/discharge.png", 1100, 800}};
  for (const auto& e : expected) {
    const std::string path = *sweep_ + "/" + e.file;
    EXPECT_EQ(test::png_size(path), std::make_pair(e.w, e.h)) << path;
    // The script states the size it wrote.
    EXPECT_NE(r.output.find("wrote " + path + " (" + std::to_string(e.w) + "x" + std::to_string(e.h) + " px)"),
              std::string::npos)
        << r.output;
  }
  for (const auto& entry : fs::recursive_directory_iterator(*sweep_))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << entry.path();
  // Titles name the scene and what is plotted; the fits carry their χ² test; each run's measured rate.
  EXPECT_EQ(r.output.find("title: " + *sweep_), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("title: small_hopper: flow rate against outlet width"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("title: small_hopper: arch heights"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("title: small_hopper: discharged mass and flow rate against time"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("title: small_hopper: time-averaged fields near the outlet"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: Beverloo, exponent 3/2: / C = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("χ²/dof = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: measured $W$ = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(*sweep_ + "/outlet_5d: W = "), std::string::npos) << r.output;
}

TEST_F(PlotStatistics, MissingOrBrokenInputsAreNamed) {
  const std::string run = test::fresh_temp_dir("plot_broken_run");
  fs::copy(*sweep_ + "/outlet_5d", run, fs::copy_options::recursive);
  fs::remove(run + "/fields.png");  // plotted by the other test, if it ran first
  fs::remove(run + "/centerline.png");
  const std::string script = test::plot_statistics_script();
  // No such folder, a folder with neither a run's nor a sweep's files.
  test::CliResult r = test::run_shell(script + " " + run + "/nowhere");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("nowhere: not a folder"), std::string::npos) << r.output;
  // A missing arch.csv.
  fs::rename(run + "/arch.csv", run + "/arch.csv.away");
  r = test::run_shell(script + " " + run);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(run + "/arch.csv: missing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run + "/fields.png"));
  fs::rename(run + "/arch.csv.away", run + "/arch.csv");
  // A fields.csv with a value that is not a number on its second data row.
  std::string fields = test::read_text(run + "/fields.csv");
  const std::size_t row2 = fields.find('\n', fields.find('\n') + 1) + 1;
  fields.replace(row2, fields.find(',', row2) - row2, "abc");
  { std::ofstream(run + "/fields.csv", std::ios::binary) << fields; }
  r = test::run_shell(script + " " + run);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(run + "/fields.csv:3: column x_m: 'abc' is not a number"), std::string::npos) << r.output;
  // A fields.csv without the contact column.
  { std::ofstream(run + "/fields.csv", std::ios::binary) << "x_m,z_m,samples,mean_vz_m_s\n0,0,1,0\n"; }
  r = test::run_shell(script + " " + run);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("fields.csv: no column contacts_per_grain"), std::string::npos) << r.output;
  // A folder that holds neither a run nor a sweep.
  fs::create_directories(run + "/empty");
  r = test::run_shell(script + " " + run + "/empty");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("neither study.json (a study), sweep.csv (a sweep) nor timeseries.csv or fields.csv (a run)"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace sg
