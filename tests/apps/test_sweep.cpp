// `sandglass sweep`: one run per outlet, the table, and the Beverloo fit files.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/paths.h"

namespace sg {
namespace {

int run(const std::string& args, std::string& output) {
  FILE* p = popen((test::cli_path() + " " + args + " 2>&1").c_str(), "r");
  char buf[4096];
  output.clear();
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) output.append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Sweep, RefusesBadOutletLists) {
  std::string out;
  EXPECT_EQ(run("sweep --outlet 4d,5x,6d", out), 1);
  EXPECT_NE(out.find("\"5x\" is not a width"), std::string::npos) << out;
  EXPECT_EQ(run("sweep --outlet 4d,6d", out), 1);
  EXPECT_NE(out.find("at least 3 widths"), std::string::npos) << out;
}

TEST(Sweep, RunsEachOutletAndFitsBeverloo) {
  const std::string dir = ::testing::TempDir() + "sandglass_sweep";
  std::system(("rm -rf '" + dir + "'").c_str());
  std::string out;
  ASSERT_EQ(run("sweep " + test::source_dir() + "/tests/data/scenes/small_hopper.toml --outlet 4d,5d,6d --time 0.6 "
                "--backend cpu --threads 2 --out " + dir, out), 0) << out;
  const std::string table = read(dir + "/sweep.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 4) << table;
  const auto fit = nlohmann::json::parse(read(dir + "/beverloo.json"));
  EXPECT_TRUE(fit.contains("fit"));
  EXPECT_GT(fit["inputs"]["bulk_density_kg_per_m3"].get<double>(), 800.0);  // a packing, not the jet
  for (const char* o : {"outlet_4d", "outlet_5d", "outlet_6d"})
    EXPECT_FALSE(read(dir + "/" + o + "/summary.json").empty()) << o;
}

}  // namespace
}  // namespace sg
