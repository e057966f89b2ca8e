// The `sandglass` command line, run as a user runs it: exit codes, messages, output files, determinism.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/backend/backend.h"
#include "support/cli.h"
#include "support/impact_harness.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

TEST(Cli, CheckPrintsDerivedQuantities) {
  const test::CliResult r = test::run_sandglass("check " + test::source_path("assets/scenes/hopper_default.toml"));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("T_R ="), std::string::npos);
  EXPECT_NE(r.output.find("0.200 T_R"), std::string::npos);
  EXPECT_NE(r.output.find("grains       3000"), std::string::npos);
  EXPECT_NE(r.output.find("memory"), std::string::npos);
  EXPECT_NE(r.output.find("neighbours   skin 0.3 d, rebuilt once a grain moved 0.5 of it\n"), std::string::npos)
      << r.output;
}

TEST(Cli, RunsThatWouldTakeNoStepOrAFramePerStepAreRefusedBeforeStepping) {
  const test::CliResult none = test::run_sandglass("run --time 1e-300 --out " + test::fresh_temp_dir("cli_no_step"));
  EXPECT_EQ(none.code, 2) << none.output;
  EXPECT_NE(none.output.find("end_time = 1e-300 s is shorter than one time step"), std::string::npos) << none.output;
  const test::CliResult frames = test::run_sandglass("run --time 1 --frames " + test::fresh_temp_dir("cli_frames") +
                                                     " --every 1e-9 --out " + test::fresh_temp_dir("cli_frames_run"));
  EXPECT_EQ(frames.code, 1) << frames.output;
  EXPECT_NE(frames.output.find("--every 1e-09: 1e-09 s is shorter than a time step"), std::string::npos)
      << frames.output;
  EXPECT_EQ(frames.output.find("progress"), std::string::npos) << frames.output;
}

TEST(Cli, CheckRefusesGrainsPlacedInsideAWall) {
  const std::string dir = test::fresh_temp_dir("cli_in_wall");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/in_wall.toml") << test::edited(test::kParticles, "position = [0.02, 0.0, 0.01]",
                                                       "position = [0.02, 0.0, -0.001]");
  const test::CliResult r = test::run_sandglass("check " + dir + "/in_wall.toml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("in_wall.toml: the grains as placed fail the run's first stability check: step 0"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("ok:"), std::string::npos) << r.output;
  std::ofstream(dir + "/fine.toml") << test::kParticles;
  EXPECT_EQ(test::run_sandglass("check " + dir + "/fine.toml").code, 0);
}

TEST(Cli, BadOrPointlessRunFlagsAreCli11ErrorsBeforeAnyWork) {
  struct Case {
    std::string args, says;
  };
  const Case cases[] = {
      {"--seed -4", "--seed: give a whole number from 0 to"},
      {"--seed 12x", "--seed: give a whole number from 0 to"},
      {"--frames F --every 0.01 --size 12", "--size: \"12\": expected WIDTHxHEIGHT in pixels"},
      {"--frames F --every 0.01 --speed-range nan:1", "--speed-range: \"nan:1\": LO and HI must be finite numbers"},
      {"--frames F --every 0.01 --region nan:1,0:1", "--region: \"nan:1,0:1\": every bound must be a finite number"},
      {"--every 0.1", "--every: sets how frames are drawn: give --frames DIR"},
      {"--size 640x480", "--size: sets how frames are drawn"},
      {"--colour-map turbo", "--colour-map: sets how frames are drawn"},
  };
  for (const Case& c : cases) {
    const test::CliResult r = test::run_sandglass("run --time 0.01 --out " + test::fresh_temp_dir("cli_flags") + " " +
                                                  c.args);
    EXPECT_EQ(r.code, 105) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(r.output.find("scene  "), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(Cli, WithoutGravityNoFlowRateIsReportedAndNoContactTimeIsMadeUp) {
  const std::string dir = test::fresh_temp_dir("cli_no_gravity");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/zero_g.toml") << test::read_text(test::source_path("tests/data/scenes/small_hopper.toml"))
                                      << "\n[physics]\ngravity = [0.0, 0.0, 0.0]\n";
  const test::CliResult c = test::run_sandglass("check " + dir + "/zero_g.toml");
  EXPECT_EQ(c.code, 0) << c.output;
  EXPECT_NE(c.output.find("Hertz        no contact time: the impact speed is 0 m/s"), std::string::npos) << c.output;
  EXPECT_EQ(c.output.find("t_c/0"), std::string::npos) << c.output;
  const test::CliResult r = test::run_sandglass("run " + dir + "/zero_g.toml --time 0.2 --no-snapshots --out " + dir +
                                                "/out");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("flow rate    not measured: no gravity along the hopper's axis"), std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(dir + "/out/summary.json"));
  EXPECT_FALSE(j["mean_flow_rate"]["valid"].get<bool>());
}

TEST(Cli, BadSceneExitsWithFileLineAndKey) {
  const std::string dir = test::fresh_temp_dir("cli_bad");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/bad.toml") << "[scene]\ntype = \"particles\"\n\n[time]\ndt = 1e-6\nend_time = 1.0\n\n"
                                      "[[materials]]\nname = \"glass\"\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\n"
                                      "density = 2500\n\n[[particles]]\nposition = [0, 0, 0]\nradius = -0.001\n"
                                      "material = \"glass\"\n";
  const test::CliResult r = test::run_sandglass("check " + dir + "/bad.toml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.toml:16: particles[0].radius: must be > 0 m"), std::string::npos) << r.output;
}

TEST(Cli, BadFlagsAreRejected) {
  EXPECT_NE(test::run_sandglass("run --threads 0").code, 0);
  EXPECT_NE(test::run_sandglass("run --backend gpu").code, 0);
  EXPECT_NE(test::run_sandglass("run --time -1").code, 0);
  EXPECT_NE(test::run_sandglass("run /no/such/scene.toml").code, 0);
  const test::CliResult r = test::run_sandglass("run --backend cuda --time 0.001 --out " +
                                                test::fresh_temp_dir("cli_cuda"));
  // Without a GPU in this build the CUDA backend says why instead of running on the CPU.
  if (r.code != 0) EXPECT_NE(r.output.find("--backend cuda: not available"), std::string::npos) << r.output;
}

// --backend auto: the GPU where there is a usable one (float, the default precision), else the CPU.
TEST(Cli, AutoBackendPicksTheGpuWhereThereIsOne) {
  const std::string out = test::fresh_temp_dir("cli_auto");
  const test::CliResult r = test::run_sandglass("run " + test::source_path("tests/data/scenes/small_hopper.toml") +
                                                " --backend auto --threads 1 --time 0.002 --no-snapshots --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(summary["backend"], cuda_available(nullptr) ? "cuda-float" : "cpu") << r.output;
}

TEST(Cli, RunWritesEveryOutput) {
  const std::string out = test::fresh_temp_dir("cli_outputs");
  const test::CliResult r = test::run_sandglass("run " + test::source_path("tests/data/scenes/small_hopper.toml") +
                                                " --backend cpu --threads 2 --time 0.3 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(summary["scene"], "small_hopper");
  // The build that made it, as --version names it.
  const test::CliResult version = test::run_sandglass("--version");
  EXPECT_EQ(version.code, 0) << version.output;
  EXPECT_NE(version.output.find("sandglass " + summary["sandglass_version"].get<std::string>()), std::string::npos)
      << version.output;
  EXPECT_EQ(summary["sandglass_version"].get<std::string>().rfind("0.1.0 (", 0), 0u) << summary.dump();
  EXPECT_EQ(summary["backend"], "cpu");
  EXPECT_EQ(summary["grains"], 500);
  EXPECT_GT(summary["steps"].get<double>(), 1000);
  EXPECT_GT(summary["particle_steps_per_second"].get<double>(), 0);
  EXPECT_GT(summary["discharged_mass_kg"].get<double>(), 0);
  EXPECT_TRUE(summary["mean_flow_rate"]["valid"].get<bool>());
  EXPECT_GT(summary["mean_flow_rate"]["kg_per_s"].get<double>(), 0);
  // 0.15 s of discharge is too short to detect a steady state (5 blocks of 0.1 s): said, not hidden.
  EXPECT_FALSE(summary["steady_state"]["detected"].get<bool>());
  EXPECT_NE(r.output.find("warning: steady state: no steady state"), std::string::npos) << r.output;
  const std::string csv = test::read_text(out + "/particles_final.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "id,x,y,z,vx,vy,vz,wx,wy,wz,radius");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 501);
  const std::string ts = test::read_text(out + "/timeseries.csv");
  EXPECT_EQ(ts.rfind("time_s,grains_in_hopper,discharged_grains,discharged_mass_kg", 0), 0u);
  EXPECT_NE(test::read_text(out + "/snapshots.pvd").find("snapshots/snapshot_000003.vtu"), std::string::npos);
  EXPECT_EQ(test::read_text(out + "/snapshots/snapshot_000003.vtu").rfind("<?xml", 0), 0u);
  // Atomic writes leave no temporary files behind.
  EXPECT_NE(std::system(("ls '" + out + "' '" + out + "/snapshots' | grep -q '\\.tmp\\.'").c_str()), 0);
}

// Two runs, and one and two threads, give bit-identical final states.
TEST(Cli, HopperRunsAreBitIdenticalAcrossRunsAndThreadCounts) {
  const std::string scene = test::source_path("tests/data/scenes/small_hopper.toml");
  std::string finals[3];
  const char* threads[3] = {"2", "2", "1"};
  for (int k = 0; k < 3; ++k) {
    const std::string out = test::fresh_temp_dir("cli_det" + std::to_string(k));
    const test::CliResult r = test::run_sandglass("run " + scene + " --backend cpu --no-snapshots --time 0.3 " +
                                                  "--threads " + std::string(threads[k]) + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    finals[k] = test::read_text(out + "/particles_final.csv");
  }
  ASSERT_GT(finals[0].size(), 10000u);
  EXPECT_TRUE(finals[0] == finals[1]) << "two runs with 2 threads differ";
  EXPECT_TRUE(finals[0] == finals[2]) << "1 and 2 threads differ";
}

// --seed fills the hopper again: the same seed gives the same run, another seed another fill; the
// summary records it; a particles scene (grains listed) refuses it with the reason.
TEST(Cli, SeedFillsTheHopperAgain) {
  const std::string scene = test::source_path("tests/data/scenes/small_hopper.toml");
  auto final_state = [&](const std::string& seed, const std::string& tag) {
    const std::string out = test::fresh_temp_dir("cli_seed" + tag);
    const test::CliResult r = test::run_sandglass("run " + scene + " --backend cpu --no-snapshots --time 0.005 " +
                                                  "--threads 1 " + seed + " --out " + out);
    EXPECT_EQ(r.code, 0) << r.output;
    const auto summary = nlohmann::json::parse(test::read_text(out + "/summary.json"));
    return std::make_pair(summary["seed"].get<std::uint64_t>(), test::read_text(out + "/particles_final.csv"));
  };
  const auto scene_seed = final_state("", "a"), seven = final_state("--seed 7", "b"),
             again = final_state("--seed 7", "c");
  EXPECT_EQ(scene_seed.first, 11u);
  EXPECT_EQ(seven.first, 7u);
  ASSERT_GT(seven.second.size(), 10000u);
  EXPECT_TRUE(seven.second == again.second) << "the same seed gave two different runs";
  EXPECT_FALSE(seven.second == scene_seed.second) << "--seed 7 gave the scene's own fill";
  EXPECT_EQ(std::count(seven.second.begin(), seven.second.end(), '\n'), 501);

  const std::string dir = test::fresh_temp_dir("cli_seed_p");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/one.toml") << "[scene]\ntype = \"particles\"\n\n[time]\ndt = 1e-6\nend_time = 1e-4\n\n"
                                      "[[materials]]\nname = \"glass\"\nyoungs_modulus = 1e7\npoisson_ratio = 0.3\n"
                                      "density = 2500\n\n[[particles]]\nposition = [0, 0, 0]\nradius = 0.001\n"
                                      "material = \"glass\"\n";
  ASSERT_EQ(test::run_sandglass("check " + dir + "/one.toml").code, 0);
  const test::CliResult r =
      test::run_sandglass("run " + dir + "/one.toml --backend cpu --seed 3 --no-snapshots --out " + dir + "/out");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--seed 3: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is a particles scene (its grains are listed)"), std::string::npos) << r.output;

  // Not a decimal whole number: refused, not read as octal or wrapped around.
  for (const char* bad : {"-1", "1x", "99999999999999999999"}) {
    const test::CliResult b = test::run_sandglass("run " + scene + " --backend cpu --time 0.001 --seed " + bad +
                                                  " --out " + dir + "/bad");
    EXPECT_EQ(b.code, 105) << bad;  // CLI11's code for a value it refuses
    EXPECT_NE(b.output.find("--seed: give a whole number"), std::string::npos) << b.output;
  }
  // A fill with no randomness (no jitter at fill_spacing = 1, one size) that deletes what discharges:
  // every seed would give the same run, so --seed is refused; with recycling it only warns.
  std::string fixed = test::read_text(scene);
  fixed.replace(fixed.find("fill_spacing = 1.1"), 18, "fill_spacing = 1.0");
  std::ofstream(dir + "/fixed.toml") << fixed;
  fixed.replace(fixed.find("fill_spacing = 1.0"), 18, "fill_spacing = 1.0\ndischarge = \"delete\"");
  std::ofstream(dir + "/fixed_delete.toml") << fixed;
  const test::CliResult del = test::run_sandglass("run " + dir +
                                                  "/fixed_delete.toml --backend cpu --time 0.001 "
                                                  "--no-snapshots --seed 4 --out " +
                                                  dir + "/del");
  EXPECT_NE(del.code, 0) << del.output;
  EXPECT_NE(del.output.find("is the same for every seed"), std::string::npos) << del.output;
  EXPECT_NE(del.output.find("every seed gives the same run"), std::string::npos) << del.output;
  const test::CliResult rec = test::run_sandglass("run " + dir +
                                                  "/fixed.toml --backend cpu --time 0.001 "
                                                  "--no-snapshots --seed 4 --out " +
                                                  dir + "/rec");
  EXPECT_EQ(rec.code, 0) << rec.output;
  EXPECT_NE(rec.output.find("only where recycled grains go in changes"), std::string::npos) << rec.output;
}

}  // namespace
}  // namespace sg
