// `sandglass ensemble` on real short runs of the small hopper: one row per seed with that run's own
// summary.json rate, the ensemble mean and standard error recomputed here from the rows, the comparison
// of two ensembles, and clear refusals of bad options and malformed files.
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

std::string small_hopper() { return test::source_dir() + "/tests/data/scenes/small_hopper.toml"; }

test::CliResult ensemble(const std::string& options, const std::string& out, const std::string& time = "0.35") {
  return test::run_sandglass("ensemble " + options + " --out " + out + " -- " + small_hopper() +
                             " --backend cpu --threads 1 --time " + time);
}

test::CliResult compare(const std::string& a, const std::string& b) {
  return test::run_sandglass("ensemble --compare " + a + " " + b);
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

TEST(EnsembleCommand, RowsAreTheRunsRatesAndTheMeanTheirMean) {
  const std::string out = test::fresh_temp_dir("ensemble_a"), cwd = test::fresh_temp_dir("ensemble_cwd");
  test::run_shell("mkdir -p '" + cwd + "'");
  // "05": a decimal 5, not an octal number. Run from an empty folder: nothing may be written outside --out.
  const test::CliResult r = test::run_shell("cd '" + cwd + "' && " + test::cli_path() +
                                            " ensemble --seeds 3 --first-seed 05 "
                                            "--jobs 2 --out " +
                                            out + " -- " + small_hopper() + " --backend cpu --threads 1 --time 0.35");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(test::run_shell("ls -A '" + cwd + "'").output, "") << "written outside --out";
  const std::vector<Row> rows = read_rows(test::read_text(out + "/ensemble.csv"));
  ASSERT_EQ(rows.size(), 3u);
  double sum = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].seed, 5 + k);
    const auto s = nlohmann::json::parse(test::read_text(out + "/seed-" + std::to_string(5 + k) + "/summary.json"));
    EXPECT_EQ(s["seed"].get<std::uint64_t>(), 5 + k);
    // The very numbers of summary.json, not a rounding of them.
    EXPECT_EQ(rows[k].rate, s["mean_flow_rate"]["kg_per_s"].get<double>());
    EXPECT_EQ(rows[k].block_error, s["mean_flow_rate"]["uncertainty_kg_per_s"].get<double>());
    sum += rows[k].rate;
  }
  // Three fills, three trajectories: the rates are not all one number.
  EXPECT_NE(rows[0].rate, rows[1].rate);
  const double mean = sum / 3;
  double var = 0;
  for (const Row& row : rows) var += (row.rate - mean) * (row.rate - mean);
  const double sem = std::sqrt(var / 2) / std::sqrt(3.0);
  char expected[128];
  std::snprintf(expected, sizeof expected, "ensemble     %.6g ± %.2g kg/s (mean ± standard error of 3 seeds", mean,
                sem);
  EXPECT_NE(r.output.find(expected), std::string::npos) << "expected \"" << expected << "\" in\n" << r.output;
  EXPECT_NE(r.output.find("run          sandglass run " + small_hopper() +
                          " --backend cpu --threads 1 --time 0.35 (seeds 5 … 7)\n"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(test::read_text(out + "/ensemble.txt"), r.output);

  // An ensemble against itself: no difference.
  const test::CliResult same = compare(out + "/ensemble.csv", out + "/ensemble.csv");
  ASSERT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("(B - A) / A = +0.00 % ± "), std::string::npos) << same.output;
  EXPECT_NE(test::run_shell("ls -a '" + out + "' | grep -q '\\.tmp\\.'").code, 0) << "a temporary file was left";
  EXPECT_EQ(test::run_shell("stat -c %a '" + out + "/ensemble.csv' '" + out + "/ensemble.txt'").output, "644\n644\n");
}

TEST(EnsembleCommand, BadOptionsAreRefusedWithTheReason) {
  const std::string out = test::fresh_temp_dir("ensemble_bad");
  const std::string runs = " --out " + out + " -- " + small_hopper() + " --backend cpu --threads 1 --time 0.35";
  const struct {
    std::string args;
    int code;
    std::string message;
  } refusals[] = {
      {"--seeds 1" + runs, 1, "--seeds 1: give at least 2 (one seed has no scatter)"},
      {"--jobs many" + runs, 1, "--jobs many: give a whole number"},
      {"--first-seed 0x10" + runs, 1, "--first-seed 0x10: give a whole number"},  // decimal digits only
      {"--jobs 0" + runs, 1, "--jobs 0: give at least 1"},
      // Before `--` only the ensemble's own options: one of `run` there is named as not expected.
      {"--seed 3" + runs, 109, "The following argument was not expected: --seed\n"},
      {"--seeds 2", 1, "--out DIR is required"},
      {"--out " + out + " --seeds", 114, "--seeds: 1 required"},
      {"--compare " + out + "/none.csv " + out + "/none.csv", 1, "none.csv: cannot be read"},
      {"--compare " + out + "/a.csv", 1, "--compare needs two ensemble.csv files"},
      {"--compare a.csv b.csv --seeds 3", 108, "excludes"},
  };
  for (const auto& r : refusals) {
    const test::CliResult refused = test::run_sandglass("ensemble " + r.args);
    EXPECT_EQ(refused.code, r.code) << r.args << ": " << refused.output;
    EXPECT_NE(refused.output.find(r.message), std::string::npos) << r.args << ": " << refused.output;
  }
  EXPECT_EQ(test::run_shell("[ ! -e '" + out + "' ] || ls -A '" + out + "'").output, "")
      << "a refused ensemble ran something";

  // A run that fails (here: a flag `run` does not know) stops the ensemble, naming its seed, exit code and log.
  const test::CliResult failed = test::run_sandglass("ensemble --seeds 2 --out " + out + " -- --no-such-flag");
  EXPECT_EQ(failed.code, 1);
  EXPECT_NE(failed.output.find("the run of seed 1 failed (exit code 109), see " + out + "/seed-1.log"),
            std::string::npos)
      << failed.output;
  EXPECT_NE(failed.output.find("not expected: --no-such-flag"), std::string::npos) << failed.output;  // the log's end
  EXPECT_TRUE(test::read_text(out + "/ensemble.csv").empty());
}

// A run without a flow rate (the outlet opens at 0.15 s) names its seed, its summary.json and why.
TEST(EnsembleCommand, ARunWithoutAFlowRateIsNamed) {
  const std::string out = test::fresh_temp_dir("ensemble_closed");
  const test::CliResult r = ensemble("--seeds 2 --jobs 2", out, "0.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("seed 1: no valid flow rate in " + out + "/seed-1/summary.json (the outlet did not open"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(test::read_text(out + "/ensemble.csv").empty());
}

// --compare on two made-up ensembles with known statistics: A = {1, 3} (mean 2, standard error 1),
// B = {2.9, 3.1} (mean 3, standard error 0.1): (B − A)/A = +50 %, ± √((0.1/2)² + (3·1/4)²) = 75.17 %.
TEST(EnsembleCommand, CompareGivesTheRelativeDifferenceAndItsError) {
  const std::string dir = test::fresh_temp_dir("ensemble_compare");
  test::run_shell("mkdir -p '" + dir + "'");
  const std::string head = "seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s\n";
  std::ofstream(dir + "/a.csv") << head << "1,1,0.1,5\n2,3,0.1,5\n";
  std::ofstream(dir + "/b.csv") << head << "1,2.9,0.1,5\n2,3.1,0.1,5\n";
  std::ofstream(dir + "/same.csv") << head << "1,2,0.1,5\n2,2,0.1,5\n";
  const test::CliResult r = compare(dir + "/a.csv", dir + "/b.csv");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("a.csv: 2 ± 1 kg/s (2 seeds)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("b.csv: 3 ± 0.1 kg/s (2 seeds)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(B - A) / A = +50.00 % ± 75.17 % (0.7 standard errors)"), std::string::npos) << r.output;
  // Two ensembles without scatter: the difference, and no pretence of a standard error.
  const test::CliResult flat = compare(dir + "/same.csv", dir + "/same.csv");
  ASSERT_EQ(flat.code, 0) << flat.output;
  EXPECT_NE(flat.output.find("+0.00 % (no standard error: every seed gave the same rate"), std::string::npos)
      << flat.output;
  // The ensembles kept in docs/ are read as they are.
  const std::string docs = test::source_dir() + "/docs/ensembles/";
  const test::CliResult kept = compare(docs + "cpu_double_16_seeds.csv", docs + "h100_float_8_seeds.csv");
  ASSERT_EQ(kept.code, 0) << kept.output;
  EXPECT_NE(kept.output.find("(16 seeds)"), std::string::npos) << kept.output;
}

// A malformed ensemble.csv is refused with its file and line and what a row may hold, never a crash.
TEST(EnsembleCommand, MalformedCsvNamesTheFileTheLineAndWhatIsAllowed) {
  const std::string dir = test::fresh_temp_dir("ensemble_malformed");
  test::run_shell("mkdir -p '" + dir + "'");
  const std::string head = "seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s\n";
  const std::string good = dir + "/good.csv";
  std::ofstream(good) << head << "1,1,0.1,5\n2,3,0.1,5\n";
  const struct {
    const char* name;
    std::string text, message;
  } cases[] = {
      {"header.csv", "seed,rate\n1,2\n", "header.csv:1: the header is \"seed,rate\"; an ensemble.csv"},
      {"word.csv", head + "1,1,0.1,5\n2,fast,0.1,5\n",
       "word.csv:3: flow_rate_kg_s \"fast\" is not a finite number; each row is"},
      {"short.csv", head + "1,1,0.1\n",
       "short.csv:2: 3 fields; each row is seed,flow_rate_kg_s,block_uncertainty_kg_s,wall_s"},
      {"seed.csv", head + "-1,1,0.1,5\n", "seed.csv:2: seed \"-1\" is not a whole number"},
      {"nan.csv", head + "1,nan,0.1,5\n2,1,0.1,5\n", "nan.csv:2: flow_rate_kg_s \"nan\" is not a finite number"},
      {"empty.csv", "", "empty.csv: empty; an ensemble.csv starts with the line seed,"},
      {"rows.csv", head, "rows.csv: no rows, only the header"},
      {"lone.csv", head + "1,1,0.1,5\n", "each ensemble needs at least 2 seeds for a standard error"},
      {"zero.csv", head + "1,0,0.1,5\n2,0,0.1,5\n",
       "zero.csv: the mean rate is 0 kg/s; a relative difference needs a mean > 0"},
  };
  for (const auto& c : cases) {
    std::ofstream(dir + "/" + c.name) << c.text;
    const test::CliResult r = compare(dir + "/" + c.name, good);
    EXPECT_EQ(r.code, 1) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.name << ": " << r.output;
  }
}

}  // namespace
}  // namespace sg
