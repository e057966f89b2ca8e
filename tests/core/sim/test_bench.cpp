// The bench's table and JSON (core/sim/bench.cpp): a CPU row has no device clock, and says so.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/sim/bench.h"

namespace sg {
namespace {

BenchRow bench_row(const std::string& backend, double device_seconds) {
  BenchRow r;
  r.scene = "silo_1m/settled", r.backend = backend, r.precision = "float";
  r.grains = 1000000, r.steps = 2000, r.wall_seconds = 0.719, r.device_seconds = device_seconds;
  r.particle_steps_per_second = 2.781e9, r.neighbor_rebuilds = 15, r.mean_contacts = 6.48;
  return r;
}

TEST(BenchOutput, TableShowsADashWhereThereIsNoDeviceClock) {
  const std::string table = bench_table({bench_row("cpu", -1), bench_row("cuda-float", 0.7)});
  EXPECT_EQ(table.find("-1.000"), std::string::npos) << table;
  EXPECT_NE(table.find("    0.719         -      2.781e+09"), std::string::npos) << table;
  EXPECT_NE(table.find("    0.719     0.700      2.781e+09"), std::string::npos) << table;
}

TEST(BenchOutput, JsonHasNullWhereThereIsNoDeviceClock) {
  const auto j = nlohmann::json::parse(bench_json({bench_row("cpu", -1), bench_row("cuda-float", 0.7)}, "test device"));
  EXPECT_EQ(j["device"], "test device");
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_TRUE(j["rows"][0]["device_seconds"].is_null());
  EXPECT_DOUBLE_EQ(j["rows"][1]["device_seconds"].get<double>(), 0.7);
  EXPECT_EQ(j["rows"][1]["neighbor_rebuilds"], 15);
}

}  // namespace
}  // namespace sg
