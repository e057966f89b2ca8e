// `sandglass study`: refused flags and scenes, a small study (2 outlets × 2 seeds of the test hopper) and
// its files, a replica against the same (outlet, seed) run alone, and runs flagged as never steady.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

std::string write_scene(const std::string& dir, const std::string& name, const std::string& text) {
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/" + name) << text;
  return dir + "/" + name;
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(Study, RefusesBadFlagsAndScenesNamingWhatToChange) {
  const std::string dir = test::fresh_temp_dir("study_refused");
  const std::string scene = write_scene(dir, "hopper.toml", test::study_hopper());
  const std::string particles = write_scene(dir, "particles.toml", test::kParticles);
  const struct {
    std::string args, says;
  } cases[] = {
      {scene + " --outlet 3d,4x", "--outlet: \"4x\" is not a width"},
      {scene + " --outlet 3d,0.012", "gives outlet_3d a second time"},
      {scene + " --outlet 3d --profile-heights 0,abc", "--profile-heights: \"abc\" is not a height"},
      {scene + " --outlet 3d --first-seed x1", "--first-seed x1: give a whole number"},
      {scene + " --outlet 3d --time 0.3", "--time 0.3 s ends before the fields' window starts"},
      {scene + " --outlet 8d", "raise hopper.height (now 0.2 m) to at least"},
      {particles + " --outlet 3d", "is a particles scene; a study needs scene.type = \"hopper\" or \"silo\""},
  };
  for (const auto& c : cases) {
    const test::CliResult r = test::run_sandglass("study " + c.args + " --backend cpu --out " + dir + "/out");
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
  }
  const test::CliResult zero = test::run_sandglass("study " + scene + " --outlet 3d --seeds 0");
  EXPECT_NE(zero.code, 0);
  EXPECT_NE(zero.output.find("--seeds"), std::string::npos) << zero.output;
}

TEST(Study, RunsEveryOutletAndSeedAsReplicasOfOneRun) {
  const std::string dir = test::fresh_temp_dir("study");
  const std::string scene = write_scene(dir, "hopper.toml", test::study_hopper());
  const std::string out = dir + "/out";
  const test::CliResult r = test::run_sandglass("study " + scene +
                                                " --outlet 3d,4d --seeds 2 --first-seed 5 --time 0.85 --backend cpu "
                                                "--threads 2 --out " +
                                                out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 outlets × 2 seeds = 4 replicas, 1204 grains"), std::string::npos) << r.output;
  for (const char* f : {"study.md", "profiles.csv", "centerline.csv", "outlet_3d/fields.csv", "outlet_3d/arch.csv",
                        "outlet_3d/centerline.csv", "outlet_4d/arch_band.csv", "outlet_4d/seed_6/timeseries.csv"})
    EXPECT_FALSE(test::read_text(out + "/" + f).empty()) << f;
  EXPECT_EQ(lines(test::read_text(out + "/study.csv")), 3u);
  EXPECT_EQ(lines(test::read_text(out + "/replicas.csv")), 5u);
  // 4 heights × 10 columns (1 d cells across 40 mm) per outlet.
  EXPECT_EQ(lines(test::read_text(out + "/profiles.csv")), 1u + 2 * 4 * 10);

  const nlohmann::json study = nlohmann::json::parse(test::read_text(out + "/study.json"));
  ASSERT_EQ(study["outlets"].size(), 2u);
  const nlohmann::json& o = study["outlets"][1];
  EXPECT_EQ(o["label"], "outlet_4d");
  EXPECT_EQ(o["geometry"]["grains"].get<int>(), 344) << "a bed 2.5 D0 deep";
  EXPECT_DOUBLE_EQ(o["geometry"]["width_m"].get<double>(), 0.04);
  EXPECT_EQ(o["steady_seeds"].get<int>(), 2);
  // The outlet's mean is over its seeds' own summaries.
  double w[2];
  for (int k = 0; k < 2; ++k) {
    const nlohmann::json s =
        nlohmann::json::parse(test::read_text(out + "/outlet_4d/seed_" + std::to_string(5 + k) + "/summary.json"));
    ASSERT_TRUE(s["steady_state"]["detected"].get<bool>()) << s.dump(2);
    w[k] = s["steady_state"]["kg_per_s"].get<double>();
    EXPECT_EQ(o["replicas"][k]["seed"].get<int>(), 5 + k);
    EXPECT_DOUBLE_EQ(o["replicas"][k]["flow_rate_kg_per_s"].get<double>(), w[k]);
  }
  EXPECT_DOUBLE_EQ(o["flow_rate_kg_per_s"]["mean"].get<double>(), 0.5 * (w[0] + w[1]));
  EXPECT_NEAR(o["flow_rate_kg_per_s"]["standard_error"].get<double>(), 0.5 * std::abs(w[0] - w[1]), 1e-15);
  EXPECT_GT(o["bulk_density_kg_per_m3"]["mean"].get<double>(), 800.0) << "a packing, not the jet";
  EXPECT_EQ(study["fits"]["beverloo"][0]["fitted"], false) << "two outlets are too few for Beverloo";
  const std::string md = test::read_text(out + "/study.md");
  EXPECT_NE(md.find("| outlet_4d | 4 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| 2/2 |"), std::string::npos) << md;

  // The replica of (4 d, seed 6) is the scene with that geometry run alone with --seed 6.
  char outlet[32];
  std::snprintf(outlet, sizeof outlet, "%.17g", o["outlet_width_m"].get<double>());
  const std::string alone = write_scene(dir, "alone.toml",
                                        test::study_hopper(o["geometry"]["grains"].get<int>(), outlet));
  const test::CliResult a = test::run_sandglass("run " + alone + " --backend cpu --threads 2 --time 0.85 --seed 6 " +
                                                "--no-snapshots --out " + dir + "/alone");
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_EQ(test::read_text(dir + "/alone/particles_final.csv"),
            test::read_text(out + "/outlet_4d/seed_6/particles_final.csv"));
  const nlohmann::json s = nlohmann::json::parse(test::read_text(dir + "/alone/summary.json"));
  EXPECT_DOUBLE_EQ(s["steady_state"]["kg_per_s"].get<double>(), w[1]);
  EXPECT_DOUBLE_EQ(s["arch_height_m"]["free_fall"].get<double>(),
                   o["replicas"][1]["arch_height_m"]["free_fall"].get<double>());
}

TEST(Study, FlagsRunsWithoutASteadyStateAndLeavesThemOut) {
  const std::string dir = test::fresh_temp_dir("study_unsteady");
  const std::string scene = write_scene(dir, "hopper.toml", test::study_hopper());
  const std::string out = dir + "/out";
  // 0.35 s of discharge: less than the 0.5 s the steady-state detector needs.
  const test::CliResult r = test::run_sandglass("study " + scene + " --outlet 3d,4d --seeds 1 --time 0.6 " +
                                                "--backend cpu --threads 2 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("every replica will be flagged as not steady"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outlet_4d seed 1 left out (no_steady_state)"), std::string::npos) << r.output;
  const nlohmann::json study = nlohmann::json::parse(test::read_text(out + "/study.json"));
  for (const auto& o : study["outlets"]) {
    EXPECT_EQ(o["steady_seeds"].get<int>(), 0);
    EXPECT_TRUE(o["flow_rate_kg_per_s"]["mean"].is_null());
    EXPECT_EQ(o["replicas"][0]["status"], "no_steady_state");
  }
  const std::string md = test::read_text(out + "/study.md");
  EXPECT_NE(md.find("- outlet_3d, seed 1: no_steady_state, left out of the means: no steady state"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 0/1 |"), std::string::npos) << md;
}

}  // namespace
}  // namespace sg
