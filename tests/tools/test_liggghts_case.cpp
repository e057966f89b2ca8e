// The LIGGGHTS side of the CPU benchmark (docs/benchmarks.md, "CPU against LIGGGHTS"): the Sandglass
// scene is valid, tools/liggghts/make_case.py turns a run's particles_final.csv into a LIGGGHTS data
// file of the same grains and the bottom plate with its slot, and, where LIGGGHTS is installed (the
// Debian package liggghts; the test skips without it), the input runs on them and keeps every grain of
// a bed that has not yet reached the open outlet.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "support/cli.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class LiggghtsCase : public test::TempDirTest {};

TEST_F(LiggghtsCase, TheFillBecomesALiggghtsCaseThatRuns) {
  const std::string src = test::source_dir();
  const std::string fill = path("fill"), lig = path("lig");
  // 200 steps of the lattice start: a short fill, all 5,000 grains still in the hopper.
  const test::CliResult run = test::run_sandglass("run " + src +
                                                  "/assets/scenes/bench/dense_bed_5000.toml --time 0.0008" +
                                                  " --threads 2 --no-snapshots --out " + fill);
  ASSERT_EQ(run.code, 0) << run.output;
  const test::CliResult made = test::run_shell("python3 " + src + "/tools/liggghts/make_case.py " + fill +
                                               "/particles_final.csv " + lig);
  ASSERT_EQ(made.code, 0) << made.output;
  const std::string data = test::read_text(lig + "/grains.data");
  EXPECT_NE(data.find("\n5000 atoms\n2 atom types\n"), std::string::npos);
  EXPECT_NE(data.find("-0.08 0.08 xlo xhi\n0.0 0.012 ylo yhi\n"), std::string::npos);
  const std::size_t atoms = data.find("\nAtoms\n\n"), velocities = data.find("\nVelocities\n\n");
  ASSERT_NE(atoms, std::string::npos);
  ASSERT_NE(velocities, std::string::npos);
  EXPECT_EQ(count_of(data.substr(atoms, velocities - atoms), " 1 0.004 2500.0 "), 5000);  // id type d ρ x y z
  const std::string stl = test::read_text(lig + "/bottom.stl");
  EXPECT_EQ(count_of(stl, "facet normal 0 0 1"), 4);
  EXPECT_NE(stl.find("vertex -0.012 0 0"), std::string::npos);                            // the slot's edge at -D0/2
  EXPECT_EQ(test::run_shell("python3 " + src + "/tools/liggghts/make_case.py").code, 1);  // usage

  if (test::run_shell("command -v liggghts").code != 0) GTEST_SKIP() << "liggghts is not installed";
  std::string input = test::read_text(src + "/tools/liggghts/dense_bed_5000.in");
  const std::size_t at = input.find("run             25000");
  ASSERT_NE(at, std::string::npos);
  input.replace(at, 21, "run             200");
  std::ofstream(lig + "/short.in") << input;
  const test::CliResult l = test::run_shell("cd " + lig + " && liggghts -in short.in -log none");
  ASSERT_EQ(l.code, 0) << l.output;
  EXPECT_NE(l.output.find("Loop time of"), std::string::npos) << l.output;
  EXPECT_NE(l.output.find("     200     5000 "), std::string::npos) << l.output;  // step, atoms: none lost yet
}

}  // namespace
}  // namespace sg
