// `sandglass sweep`: one run per outlet, the table, and the Beverloo fit files.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.h"
#include "support/paths.h"

namespace sg {
namespace {

TEST(Sweep, RefusesBadOutletLists) {
  test::CliResult r = test::run_sandglass("sweep --outlet 4d,5x,6d");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("\"5x\" is not a width"), std::string::npos) << r.output;
  r = test::run_sandglass("sweep --outlet 4d,5d,6d,");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("has an empty item"), std::string::npos) << r.output;
  r = test::run_sandglass("sweep --outlet 4d,5d,0.5d");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("an outlet is at least one grain diameter"), std::string::npos) << r.output;
  r = test::run_sandglass("sweep --outlet 4d,6d");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("at least 3 widths"), std::string::npos) << r.output;
  // The default hopper is 0.16 m = 40 d wide: 100 d is refused before any run, as the scene's key would be.
  r = test::run_sandglass("sweep --outlet 4d,6d,100d --out " + test::fresh_temp_dir("sweep_wide"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find("--outlet: 100d (0.4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is not smaller than the hopper's width (0.16"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("sweep: D0"), std::string::npos) << r.output;
}

TEST(Sweep, RunsEachOutletAndFitsBeverloo) {
  const std::string dir = test::fresh_temp_dir("sweep");
  const test::CliResult r = test::run_sandglass("sweep " + test::source_dir() +
                                                "/tests/data/scenes/small_hopper.toml --outlet 4d,5d,6d " +
                                                "--time 0.6 --backend cpu --threads 2 --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string table = test::read_text(dir + "/sweep.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4) << table;
  const auto fit = nlohmann::json::parse(test::read_text(dir + "/beverloo.json"));
  EXPECT_TRUE(fit.contains("fit"));
  EXPECT_GT(fit["inputs"]["bulk_density_kg_per_m3"].get<double>(), 800.0);  // a packing, not the jet
  for (const char* o : {"outlet_4d", "outlet_5d", "outlet_6d"})
    EXPECT_FALSE(test::read_text(dir + "/" + o + "/summary.json").empty()) << o;
}

}  // namespace
}  // namespace sg
