// `sandglass run` of a scene that blows up: exit code 3, a message naming step, time and grain, and the
// last good state written next to the other outputs.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.h"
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

}  // namespace
}  // namespace sg
