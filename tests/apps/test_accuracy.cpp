// `sandglass accuracy` as a user runs it: a short sweep on the CPU writes accuracy.csv with the front
// marked and the plotting script beside it; bad lists are refused naming the flag.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli.h"

namespace sg {
namespace {

int count_lines_containing(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find(what) != std::string::npos;
  return n;
}

TEST(AccuracyCli, ShortCpuSweepWritesTheTable) {
  const std::string out = test::fresh_temp_dir("accuracy");
  // One thread: a few hundred grains gain nothing from more, and a busy machine makes them slower.
  const auto r = test::run_sandglass("accuracy --backend cpu --threads 1 --dt 0.4,0.5 --skin 0.3 --reference-dt 0.45 "
                                     "--reference-seeds 2 --grains 200 --hopper-time 0.75 --settle-time 0.1 --no-plot --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string csv = test::read_text(out + "/accuracy.csv");
  EXPECT_EQ(count_lines_containing(csv, "impact,cpu,double,"), 2);
  EXPECT_EQ(count_lines_containing(csv, "impact_restitution,cpu,double,"), 2);
  EXPECT_EQ(count_lines_containing(csv, "hopper_flow_rate,cpu,double,"), 3);  // the reference + 2 dt
  EXPECT_EQ(count_lines_containing(csv, ",reference,"), 2);                   // flow rate and arch rows
  EXPECT_EQ(count_lines_containing(csv, "mean of 2 seeds"), 2);               // the reference of 2 seeds
  EXPECT_GE(count_lines_containing(csv, ",yes,"), 1);                         // something is on a front
  EXPECT_NE(r.output.find("within noise"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plot_accuracy.py"), std::string::npos);            // how to draw it later
  EXPECT_NE(test::read_text(out + "/plot_accuracy.py").find("Pareto"), std::string::npos);
}

// The reference is kept as reference.json; a later sweep of the same configuration uses it without
// running it again, and one of another configuration is refused naming what differs.
TEST(AccuracyCli, ASecondSweepReusesTheReference) {
  const std::string first = test::fresh_temp_dir("accuracy_ref1"), second = test::fresh_temp_dir("accuracy_ref2");
  const std::string common = "accuracy --backend cpu --threads 1 --cases hopper --skin 0.3 "
                             "--hopper-time 0.75 --settle-time 0.1 --no-plot --grains ";
  const auto a = test::run_sandglass(common + "200 --dt 0.45,0.5 --reference-dt 0.45 --out " + first);
  ASSERT_EQ(a.code, 0) << a.output;
  // 0.45 T_R in double is the reference's own configuration: run once, as the reference.
  EXPECT_EQ(count_lines_containing(test::read_text(first + "/accuracy.csv"), "hopper_flow_rate,cpu,double,"), 2);
  ASSERT_NE(test::read_text(first + "/reference.json").find("\"dt_over_rayleigh\": 0.45"), std::string::npos);
  const auto b = test::run_sandglass(common + "200 --dt 0.4,0.45 --reference-from " + first + "/reference.json --out " + second);
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_NE(b.output.find("accuracy: reference from " + first + "/reference.json (cpu, dt = 0.45 T_R"), std::string::npos)
      << b.output;
  EXPECT_EQ(b.output.find("dt = 0.45 T_R, skin 0.3 d, seed"), std::string::npos) << "the reference ran again";
  EXPECT_EQ(b.output.find("warning"), std::string::npos) << "the same build made the reference: " << b.output;
  // The reference rows of both tables are the same numbers.
  auto reference_rows = [](const std::string& csv) {
    std::istringstream in(csv);
    std::string line, rows;
    while (std::getline(in, line))
      if (line.find(",reference,") != std::string::npos) rows += line + "\n";
    return rows;
  };
  const std::string ref_rows = reference_rows(test::read_text(first + "/accuracy.csv"));
  EXPECT_EQ(std::count(ref_rows.begin(), ref_rows.end(), '\n'), 2);
  EXPECT_EQ(reference_rows(test::read_text(second + "/accuracy.csv")), ref_rows);
  EXPECT_EQ(count_lines_containing(test::read_text(second + "/accuracy.csv"), "hopper_flow_rate,cpu,double,0.4,"), 1);
  EXPECT_EQ(count_lines_containing(test::read_text(second + "/accuracy.csv"), "hopper_flow_rate,cpu,double,"), 2);

  // A reference made by another build is used (its key matches), with a warning naming both builds.
  std::string text = test::read_text(first + "/reference.json");
  const std::string stamp = "\"sandglass_version\": \"";
  const auto at = text.find(stamp);
  ASSERT_NE(at, std::string::npos) << text;
  text.insert(at + stamp.size(), "0.0.9 (older) was ");
  const std::string older = test::fresh_temp_dir("accuracy_ref_older");
  ASSERT_EQ(std::system(("mkdir -p '" + older + "'").c_str()), 0);
  std::ofstream(older + "/reference.json") << text;
  const auto c = test::run_sandglass(common + "200 --dt 0.4 --reference-from " + older + "/reference.json --out " + second);
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_NE(c.output.find("reference.json was made by sandglass 0.0.9 (older) was "), std::string::npos) << c.output;
  EXPECT_NE(c.output.find("run it again if the physics changed"), std::string::npos) << c.output;

  const auto other = test::run_sandglass(common + "150 --dt 0.4 --reference-from " + first +
                                         "/reference.json --out " + second);
  EXPECT_EQ(other.code, 1) << other.output;
  EXPECT_NE(other.output.find("key.grains is 200, this sweep has 150"), std::string::npos) << other.output;
  const auto both = test::run_sandglass(common + "200 --reference-seeds 2 --reference-from " + first + "/reference.json --out " + second);
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.output.find("excludes"), std::string::npos) << both.output;
}

// --rebuild sweeps the rebuild trigger: one row pair per trigger, named in the rebuild column.
TEST(AccuracyCli, RebuildTriggersAreSwept) {
  const std::string out = test::fresh_temp_dir("accuracy_rebuild");
  const auto r = test::run_sandglass("accuracy --backend cpu --threads 1 --cases hopper --dt 0.5 --skin 0.3 "
                                     "--rebuild 0.5,1 --reference-dt 0.45 --grains 200 --hopper-time 0.75 "
                                     "--settle-time 0.1 --no-plot --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string csv = test::read_text(out + "/accuracy.csv");
  EXPECT_EQ(count_lines_containing(csv, "hopper_flow_rate,cpu,double,0.5,0.3,half_skin,sweep"), 1) << csv;
  EXPECT_EQ(count_lines_containing(csv, "hopper_flow_rate,cpu,double,0.5,0.3,1_skin,sweep"), 1) << csv;
  EXPECT_EQ(count_lines_containing(csv, "hopper_flow_rate,cpu,double,0.45,0.3,half_skin,reference"), 1) << csv;
  EXPECT_NE(test::read_text(out + "/reference.json").find("\"rebuild_trigger\": 0.5"), std::string::npos);
}

TEST(AccuracyCli, BadListsNameTheFlag) {
  const std::string out = test::fresh_temp_dir("accuracy_bad");
  struct Bad { std::string flags, says; };
  for (const Bad& b : {Bad{"--dt 0.1,0", "--dt: \"0\" is not allowed"}, Bad{"--dt 0.1,x", "--dt: \"x\""},
                       Bad{"--skin 3", "--skin: \"3\""}, Bad{"--rebuild 0.5,1.5", "--rebuild: \"1.5\" is not allowed"}, Bad{"--cases impact,silo", "--cases: \"silo\" is not one of"},
                       Bad{"--precision float", "--precision: \"float\" is not one of double"}}) {
    const auto r = test::run_sandglass("accuracy --backend cpu --no-plot --out " + out + " " + b.flags);
    EXPECT_EQ(r.code, 1) << b.flags << "\n" << r.output;
    EXPECT_NE(r.output.find(b.says), std::string::npos) << b.flags << "\n" << r.output;
  }
}

}  // namespace
}  // namespace sg
