// `sandglass run` of a scene that blows up: exit code 3, a message naming step, time and grain, and the
// last good state written next to the other outputs.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

// Two grains of kParticles, the second pushed at the first at 2 m/s, at dt = 4 T_R (allowed by the
// unsafe flag): the contact cannot be resolved and the grains run into each other.
std::string exploding_scene() {
  std::string s = test::edited(test::kParticles, "dt = 5e-7", "dt_fraction = 4.0\nallow_unsafe_dt = true");
  s = test::edited(s, "position = [0.02, 0.0, 0.01]", "position = [0.0105, 0.0, 0.01]\nvelocity = [-2.0, 0.0, 0.0]");
  return s;
}

TEST(CliUnstable, RunStopsWithExitCode3AndWritesTheLastGoodState) {
  const std::string dir = test::fresh_temp_dir("cli_unstable");
  const std::string out = dir + "/out";
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/boom.toml") << exploding_scene();
  const test::CliResult r = test::run_sandglass("run " + dir + "/boom.toml --out " + out + " --no-snapshots");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("error: unstable run stopped at step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("grain id "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particles_last_good.csv"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out + "/instability.json"));
  EXPECT_GT(j["step"].get<long long>(), j["last_good_step"].get<long long>());
  EXPECT_GE(j["grain_id"].get<int>(), 0);
  EXPECT_GT(j["value"].get<double>(), j["limit"].get<double>());
  const std::string csv = test::read_text(out + "/particles_last_good.csv");
  EXPECT_EQ(csv.rfind("id,x,y,z,vx,vy,vz,wx,wy,wz,radius\n", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);  // header + two grains
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_FALSE(test::read_text(out + "/timeseries.csv").empty());
}

// With the checks off nothing stops the blow-up at its first step; the run must still not end as a
// success with meaningless numbers (nor with a signal).
TEST(CliUnstable, ABlowUpWithTheChecksOffIsAClearErrorNotASuccess) {
  const std::string dir = test::fresh_temp_dir("cli_unstable_unchecked");
  std::system(("mkdir -p '" + dir + "'").c_str());
  // The small test hopper with 50 grains at dt = 3 T_R: grains overflow to NaN within 0.02 s.
  std::string scene = test::read_text(test::source_dir() + "/tests/data/scenes/small_hopper.toml");
  scene = test::edited(scene, "dt_fraction = 0.2", "dt_fraction = 3\nallow_unsafe_dt = true");
  scene = test::edited(scene, "count = 500", "count = 50");
  std::ofstream(dir + "/boom.toml") << scene << "\n[stability]\nenabled = false\n";
  const test::CliResult r = test::run_sandglass("run " + dir + "/boom.toml --out " + dir + "/out --no-snapshots");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("error: the run blew up by t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("[stability] enabled = false"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("done "), std::string::npos) << r.output;
  // With the checks on, at a coarse cadence (the blow-up falls between two checks): exit 3 and the
  // last healthy state, never a signal.
  std::ofstream(dir + "/checked.toml") << scene << "\n[stability]\ncheck_every = 0.005\n";
  const test::CliResult c = test::run_sandglass("run " + dir + "/checked.toml --out " + dir +
                                                "/checked --no-snapshots");
  EXPECT_EQ(c.code, 3) << c.output;
  EXPECT_NE(c.output.find("error: unstable run stopped at step "), std::string::npos) << c.output;
  EXPECT_NE(test::read_text(dir + "/checked/particles_last_good.csv").find("id,x,y,z"), std::string::npos);
}

// What a command prints must reach its destination: stdout on a full device is an error.
TEST(CliUnstable, OutputThatCannotBeWrittenIsAnError) {
  for (const char* args : {"--version", "--help", "check", "default-scene"}) {
    const test::CliResult r = test::run_shell("{ " + test::cli_path() + " " + args + " > /dev/full; }");
    EXPECT_EQ(r.code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("error: cannot write the standard output"), std::string::npos) << args << "\n" << r.output;
  }
}

}  // namespace
}  // namespace sg
