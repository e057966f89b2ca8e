// The `sandglass` command line, run as a user runs it: exit codes, messages, output files, determinism.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/impact_harness.h"

namespace sg {
namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result sandglass(const std::string& args) {
  const std::string cmd = std::string(SANDGLASS_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  Result r{-1, {}};
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string temp_dir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "sandglass_cli_" + name;
  std::system(("rm -rf '" + d + "'").c_str());
  return d;
}

TEST(Cli, CheckPrintsDerivedQuantities) {
  const Result r = sandglass("check " + test::source_path("assets/scenes/hopper_default.toml"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("T_R ="), std::string::npos);
  EXPECT_NE(r.output.find("0.200 T_R"), std::string::npos);
  EXPECT_NE(r.output.find("grains       3000"), std::string::npos);
  EXPECT_NE(r.output.find("memory"), std::string::npos);
}

TEST(Cli, BadSceneExitsWithFileLineAndKey) {
  const std::string dir = temp_dir("bad");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/bad.toml") << "[scene]\ntype = \"particles\"\n\n[time]\ndt = 1e-6\nend_time = 1.0\n\n"
                                      "[[materials]]\nname = \"glass\"\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\n"
                                      "density = 2500\n\n[[particles]]\nposition = [0, 0, 0]\nradius = -0.001\n"
                                      "material = \"glass\"\n";
  const Result r = sandglass("check " + dir + "/bad.toml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.toml:16: particles[0].radius: must be > 0 m"), std::string::npos) << r.output;
}

TEST(Cli, BadFlagsAreRejected) {
  EXPECT_NE(sandglass("run --threads 0").code, 0);
  EXPECT_NE(sandglass("run --backend gpu").code, 0);
  EXPECT_NE(sandglass("run --time -1").code, 0);
  EXPECT_NE(sandglass("run /no/such/scene.toml").code, 0);
  const Result r = sandglass("run --backend cuda --time 0.001 --out " + temp_dir("cuda"));
  // Without a GPU in this build the CUDA backend says why instead of running on the CPU.
  if (r.code != 0) EXPECT_NE(r.output.find("--backend cuda: not available"), std::string::npos) << r.output;
}

TEST(Cli, RunWritesEveryOutput) {
  const std::string out = temp_dir("outputs");
  const Result r = sandglass("run " + test::source_path("tests/data/scenes/small_hopper.toml") +
                             " --backend cpu --threads 2 --time 0.3 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(read(out + "/summary.json"));
  EXPECT_EQ(summary["scene"], "small_hopper");
  EXPECT_EQ(summary["backend"], "cpu");
  EXPECT_EQ(summary["grains"], 500);
  EXPECT_GT(summary["steps"].get<double>(), 1000);
  EXPECT_GT(summary["particle_steps_per_second"].get<double>(), 0);
  EXPECT_GT(summary["discharged_mass_kg"].get<double>(), 0);
  EXPECT_TRUE(summary["mean_flow_rate"]["valid"].get<bool>());
  EXPECT_GT(summary["mean_flow_rate"]["kg_per_s"].get<double>(), 0);
  const std::string csv = read(out + "/particles_final.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "id,x,y,z,vx,vy,vz,wx,wy,wz,radius");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 501);
  const std::string ts = read(out + "/timeseries.csv");
  EXPECT_EQ(ts.rfind("time_s,grains_in_hopper,discharged_grains,discharged_mass_kg", 0), 0u);
  EXPECT_NE(read(out + "/snapshots.pvd").find("snapshots/snapshot_000003.vtu"), std::string::npos);
  EXPECT_EQ(read(out + "/snapshots/snapshot_000003.vtu").rfind("<?xml", 0), 0u);
  // Atomic writes leave no temporary files behind.
  EXPECT_NE(std::system(("ls '" + out + "' '" + out + "/snapshots' | grep -q '\\.tmp\\.'").c_str()), 0);
}

// Two runs, and one and two threads, give bit-identical final states.
TEST(Cli, HopperRunsAreBitIdenticalAcrossRunsAndThreadCounts) {
  const std::string scene = test::source_path("tests/data/scenes/small_hopper.toml");
  std::string finals[3];
  const char* threads[3] = {"2", "2", "1"};
  for (int k = 0; k < 3; ++k) {
    const std::string out = temp_dir("det" + std::to_string(k));
    const Result r = sandglass("run " + scene + " --backend cpu --no-snapshots --time 0.3 --threads " +
                               std::string(threads[k]) + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    finals[k] = read(out + "/particles_final.csv");
  }
  ASSERT_GT(finals[0].size(), 10000u);
  EXPECT_TRUE(finals[0] == finals[1]) << "two runs with 2 threads differ";
  EXPECT_TRUE(finals[0] == finals[2]) << "1 and 2 threads differ";
}

}  // namespace
}  // namespace sg
