// `sandglass bench`, run as a user runs it: the table, the JSON file, the row's fields, bad flags. On the
// CPU with the smallest case, so that it takes a fraction of a second; the GPU rows are measured by
// tools/gpu_check.sh (docs/benchmarks.md).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <cstdlib>
#include <string>

#include "support/cli.h"

namespace sg {
namespace {

TEST(BenchCommand, RowGoesToTheTableAndTheJsonFile) {
  const std::string dir = test::fresh_temp_dir("bench_cli");
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  const std::string json = dir + "/bench.json";
  const test::CliResult r = test::run_sandglass(
      "bench --backend cpu --threads 1 --specialisations --only hopper_2d_1000/specialised --scale 0.01 --json " + json);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("hopper_2d_1000/specialised                      1000 cpu          double         30"),
            std::string::npos)
      << r.output;
  const auto j = nlohmann::json::parse(test::read_text(json));
  EXPECT_NE(j["device"].get<std::string>().find("cores"), std::string::npos) << j.dump();
  EXPECT_FALSE(j["sandglass_version"].get<std::string>().empty()) << j.dump();
  ASSERT_EQ(j["rows"].size(), 1u) << j.dump();
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["scene"], "hopper_2d_1000/specialised");
  EXPECT_EQ(row["grains"], 1000);
  EXPECT_EQ(row["steps"], 30);
  EXPECT_TRUE(row["device_seconds"].is_null()) << "no device clock on the CPU";
  EXPECT_GT(row["wall_seconds"].get<double>(), 0);
  EXPECT_NEAR(row["particle_steps_per_second"].get<double>(), 1000.0 * 30 / row["wall_seconds"].get<double>(),
              1e-6 * row["particle_steps_per_second"].get<double>());
  EXPECT_GT(row["mean_contacts_per_grain"].get<double>(), 1.0);
}

TEST(BenchCommand, BadFlagsAreRejected) {
  const test::CliResult none = test::run_sandglass("bench --backend cpu --only no_such_case");
  EXPECT_EQ(none.code, 1) << none.output;
  EXPECT_NE(none.output.find("--only no_such_case: no bench case's name contains it; the cases are "
                             "hopper_default/discharging, wide_hopper_1m/settled"),
            std::string::npos)
      << none.output;
  EXPECT_NE(test::run_sandglass("bench --backend gpu").code, 0);
  EXPECT_NE(test::run_sandglass("bench --precision half").code, 0);
  EXPECT_NE(test::run_sandglass("bench --scale 0").code, 0);
}

}  // namespace
}  // namespace sg
