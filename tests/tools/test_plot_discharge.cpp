// tools/plot_statistics.py on a run folder without fields.csv (made-up timeseries.csv and summary.json):
// it draws discharge.png, the discharged mass and the flow rate against time, with the measured rate's
// window, W ± σ, the steady state and the opening in the legend; a run without a measured rate says why,
// and a missing summary.json is named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli.h"
#include "support/plot_check.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

// A discharge opened at 0.3 s at 0.05 kg/s, sampled every 12.5 ms up to 2.5 s, and the summary of it.
void write_made_up_run(const std::string& dir, bool measured) {
  std::filesystem::create_directories(dir);
  std::ofstream ts(dir + "/timeseries.csv");
  ts << "time_s,grains_in_hopper,discharged_grains,discharged_mass_kg,kinetic_energy_translational_J,"
        "kinetic_energy_rotational_J,mean_contacts\n";
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.0125 * i, m = t > 0.3 ? 0.05 * (t - 0.3) : 0.0;
    ts << t << "," << 3000 - static_cast<int>(m / 1e-4) << "," << static_cast<int>(m / 1e-4) << "," << m
       << ",0.1,0.01,3.2\n";
  }
  std::ofstream(dir + "/summary.json")
      << "{\"scene\": \"made_up_hopper\", \"outlet_open_time_s\": 0.3, \"mean_flow_rate\": {\"valid\": "
      << (measured ? "true, \"kg_per_s\": 0.05, \"uncertainty_kg_per_s\": 0.0012"
                   : "false, \"kg_per_s\": null, \"uncertainty_kg_per_s\": null")
      << ", \"window_start_s\": 0.8, \"window_end_s\": 2.5, \"samples\": 137, \"note\": \""
      << (measured ? "block errors" : "made-up: fewer than 3 samples in the window") << "\"}, \"steady_state\": "
      << (measured ? "{\"detected\": true, \"criterion\": \"c\", \"block_s\": 0.1, \"start_s\": 0.55, \"kg_per_s\": "
                     "0.05, \"uncertainty_kg_per_s\": 0.001, \"window_end_s\": 2.5, \"first_half_kg_per_s\": 0.0497, "
                     "\"first_half_uncertainty_kg_per_s\": 0.0011, \"second_half_kg_per_s\": 0.0503, "
                     "\"second_half_uncertainty_kg_per_s\": 0.0012, \"drifting\": false}"
                   : "{\"detected\": false, \"criterion\": \"made-up: no 0.1 s block agrees with 4 later ones\", "
                     "\"block_s\": 0.1}")
      << "}\n";
}

class PlotDischarge : public test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    if (const std::string why = test::cannot_plot(); !why.empty()) GTEST_SKIP() << why;
  }
};

TEST_F(PlotDischarge, RunWithoutFieldsGetsItsDischargePlot) {
  const std::string run = path("run");
  write_made_up_run(run, true);
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " --legends " + run);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test::png_size(run + "/discharge.png"), std::make_pair(1100, 800));
  EXPECT_NE(r.output.find("wrote " + run + "/discharge.png (1100x800 px)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("title: made_up_hopper: discharged mass and flow rate against time"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("legend: measured $W$ = 0.05 ± 0.0012 kg/s (1 σ) over 0.8–2.5 s, band ± σ"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("legend: flow-rate window (summary.json)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: rate over 0.1 s blocks (timeseries.csv)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: steady from 0.55 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(not drifting): 0.0497 ± 0.0011, 0.0503 ± 0.0012 kg/s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("legend: outlet opens at 0.3 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(run + ": no fields.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(run + "/fields.png"));
}

TEST_F(PlotDischarge, RunWithoutAMeasuredRateSaysWhy) {
  const std::string run = path("run");
  write_made_up_run(run, false);
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " --legends " + run);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test::png_size(run + "/discharge.png"), std::make_pair(1100, 800));
  EXPECT_NE(r.output.find("legend: no flow rate measured: made-up: fewer than 3 samples in the window"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("legend: no steady state detected: made-up: no 0.1 s block agrees"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("measured $W$"), std::string::npos) << r.output;
}

TEST_F(PlotDischarge, MissingSummaryIsNamed) {
  const std::string run = path("run");
  write_made_up_run(run, true);
  std::filesystem::remove(run + "/summary.json");
  const test::CliResult r = test::run_shell(test::plot_statistics_script() + " " + run);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("plot_statistics: error: " + run + "/summary.json: missing"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(run + "/discharge.png"));
}

}  // namespace
}  // namespace sg
