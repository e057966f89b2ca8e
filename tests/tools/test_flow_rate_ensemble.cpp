// tools/flow_rate_ensemble.sh on real short runs of the small hopper: one row per seed with that run's
// own summary.json rate, the ensemble mean and standard error recomputed here from the rows, the
// comparison of two ensembles, and clear refusals of bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/paths.h"

namespace sg {
namespace {

std::string script() { return test::source_dir() + "/tools/flow_rate_ensemble.sh"; }

test::CliResult ensemble(const std::string& options, const std::string& out) {
  return test::run_shell("SANDGLASS_CLI=" + test::cli_path() + " bash " + script() + " " + options + " --out " + out +
                         " -- " + test::source_dir() + "/tests/data/scenes/small_hopper.toml --backend cpu --threads 1 "
                         "--time 0.35");
}

struct Row {
  std::uint64_t seed;
  double rate, block_error;
};

std::vector<Row> read_rows(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r{};
    double wall = 0;
    EXPECT_EQ(std::sscanf(line.c_str(), "%lu,%lf,%lf,%lf", &r.seed, &r.rate, &r.block_error, &wall), 4) << line;
    rows.push_back(r);
  }
  return rows;
}

TEST(FlowRateEnsemble, RowsAreTheRunsRatesAndTheMeanTheirMean) {
  const std::string out = test::fresh_temp_dir("ensemble_a");
  // "05": a decimal 5, not an octal number.
  const test::CliResult r = ensemble("--seeds 3 --first-seed 05 --jobs 2", out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::vector<Row> rows = read_rows(test::read_text(out + "/ensemble.csv"));
  ASSERT_EQ(rows.size(), 3u);
  double sum = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].seed, 5 + k);
    const auto s = nlohmann::json::parse(test::read_text(out + "/seed-" + std::to_string(5 + k) + "/summary.json"));
    EXPECT_EQ(s["seed"].get<std::uint64_t>(), 5 + k);
    EXPECT_DOUBLE_EQ(rows[k].rate, s["mean_flow_rate"]["kg_per_s"].get<double>());
    EXPECT_DOUBLE_EQ(rows[k].block_error, s["mean_flow_rate"]["uncertainty_kg_per_s"].get<double>());
    sum += rows[k].rate;
  }
  // Three fills, three trajectories: the rates are not all one number.
  EXPECT_NE(rows[0].rate, rows[1].rate);
  const double mean = sum / 3;
  double var = 0;
  for (const Row& row : rows) var += (row.rate - mean) * (row.rate - mean);
  const double sem = std::sqrt(var / 2) / std::sqrt(3.0);
  char expected[128];
  std::snprintf(expected, sizeof expected, "ensemble     %.6g ± %.2g kg/s (mean ± standard error of 3 seeds", mean, sem);
  EXPECT_NE(r.output.find(expected), std::string::npos) << "expected \"" << expected << "\" in\n" << r.output;
  EXPECT_EQ(test::read_text(out + "/ensemble.txt"), r.output);

  // An ensemble against itself: no difference.
  const test::CliResult same = test::run_shell("bash " + script() + " --compare " + out + "/ensemble.csv " + out + "/ensemble.csv");
  ASSERT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("(B - A) / A = +0.00 % ± "), std::string::npos) << same.output;
  EXPECT_NE(test::run_shell("ls -a '" + out + "' | grep -q '^\\.ensemble'").code, 0) << "a temporary file was left";
  EXPECT_EQ(test::run_shell("stat -c %a '" + out + "/ensemble.csv'").output, "644\n");
}

TEST(FlowRateEnsemble, BadOptionsAreRefusedWithTheReason) {
  const std::string out = test::fresh_temp_dir("ensemble_bad");
  const test::CliResult one = ensemble("--seeds 1", out);
  EXPECT_EQ(one.code, 2);
  EXPECT_NE(one.output.find("--seeds 1: give at least 2 (one seed has no scatter)"), std::string::npos) << one.output;
  const test::CliResult word = ensemble("--jobs many", out);
  EXPECT_EQ(word.code, 2);
  EXPECT_NE(word.output.find("--jobs many: give a whole number"), std::string::npos) << word.output;
  const test::CliResult unknown = ensemble("--seed 3", out);
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.output.find("unknown option \"--seed\""), std::string::npos) << unknown.output;
  const test::CliResult missing = test::run_shell("bash " + script() + " --compare " + out + "/none.csv " + out + "/none.csv");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("none.csv: cannot be read"), std::string::npos) << missing.output;
  // A run that fails (here: a flag `run` does not know) stops the ensemble with a pointer to its log.
  const test::CliResult failed = test::run_shell("SANDGLASS_CLI=" + test::cli_path() + " bash " + script() +
                                                 " --seeds 2 --out " + out + " -- --no-such-flag");
  EXPECT_EQ(failed.code, 2);
  EXPECT_NE(failed.output.find("the run of seed 1 failed, see " + out + "/seed-1.log"), std::string::npos) << failed.output;
  const test::CliResult no_value = ensemble("--seeds", out);
  EXPECT_EQ(no_value.code, 2);
  EXPECT_NE(no_value.output.find("--seeds needs a value"), std::string::npos) << no_value.output;
}

// --compare on two made-up ensembles with known statistics: A = {1, 3} (mean 2, standard error 1),
// B = {2.9, 3.1} (mean 3, standard error 0.1): (B − A)/A = +50 %, ± √((0.1/2)² + (3·1/4)²) = 75.17 %.
TEST(FlowRateEnsemble, CompareGivesTheRelativeDifferenceAndItsError) {
  const std::string dir = test::fresh_temp_dir("ensemble_compare");
  test::run_shell("mkdir -p '" + dir + "'");
  const std::string head = "seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s\n";
  std::ofstream(dir + "/a.csv") << head << "1,1,0.1,5\n2,3,0.1,5\n";
  std::ofstream(dir + "/b.csv") << head << "1,2.9,0.1,5\n2,3.1,0.1,5\n";
  std::ofstream(dir + "/same.csv") << head << "1,2,0.1,5\n2,2,0.1,5\n";
  const test::CliResult r = test::run_shell("bash " + script() + " --compare " + dir + "/a.csv " + dir + "/b.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("a.csv: 2 ± 1 kg/s (2 seeds)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("b.csv: 3 ± 0.1 kg/s (2 seeds)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(B - A) / A = +50.00 % ± 75.17 % (0.7 standard errors)"), std::string::npos) << r.output;
  // Two ensembles without scatter: the difference, and no pretence of a standard error.
  const test::CliResult flat = test::run_shell("bash " + script() + " --compare " + dir + "/same.csv " + dir + "/same.csv");
  ASSERT_EQ(flat.code, 0) << flat.output;
  EXPECT_NE(flat.output.find("+0.00 % (no standard error: every seed gave the same rate"), std::string::npos) << flat.output;
}

}  // namespace
}  // namespace sg
