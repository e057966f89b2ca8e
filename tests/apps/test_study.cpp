// `sandglass study`: refused flags and scenes, a small study (2 outlets × 2 seeds of the test hopper) and
// its files, a replica against the same (outlet, seed) run alone, runs flagged as never steady or
// stopped as unstable, and a study split over 2 MPI ranks against the same study in one process.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.h"
#include "support/paths.h"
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
      {scene + " --outlet 3d,4d,", "--outlet: \"3d,4d,\" has an empty item (a comma too many?)"},
      {scene + " --outlet 1e-300", "--outlet: \"1e-300\" is 2.5e-298 grain diameters; an outlet is at least one"},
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

TEST(Study, AnUnstableReplicaIsLeftOutAndTheStudyStillWritesItsFiles) {
  const std::string dir = test::fresh_temp_dir("study_unstable");
  // dt = 4 T_R cannot resolve a contact: the one replica blows up while the fill settles.
  const std::string scene = write_scene(dir, "hopper.toml",
                                        test::edited(test::study_hopper(), "dt_fraction = 0.2",
                                                     "dt_fraction = 4.0\nallow_unsafe_dt = true"));
  const std::string out = dir + "/out";
  const test::CliResult r = test::run_sandglass("study " + scene + " --outlet 3d --seeds 1 --time 0.6 " +
                                                "--backend cpu --threads 2 --out " + out);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("outlet_3d seed 1 left out (unstable)"), std::string::npos) << r.output;
  const nlohmann::json study = nlohmann::json::parse(test::read_text(out + "/study.json"));
  EXPECT_EQ(study["outlets"][0]["replicas"][0]["status"], "unstable");
  EXPECT_EQ(study["outlets"][0]["steady_seeds"].get<int>(), 0);
  EXPECT_EQ(lines(test::read_text(out + "/study.csv")), 2u);
  EXPECT_FALSE(test::read_text(out + "/outlet_3d/seed_1/instability.json").empty());
}

// mpirun as CI runs it: as root, on a machine whose cores may be fewer than the ranks, without the
// shared-memory transport's kernel-assisted copies (refused inside containers).
std::string mpirun(int ranks) {
  return "OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_rmaps_base_oversubscribe=1 mpirun "
         "--allow-run-as-root -n " +
         std::to_string(ranks) + " ";
}

TEST(Study, TwoMpiRanksWriteTheFilesOfOneProcess) {
#ifndef SANDGLASS_CLI_MPI
  GTEST_SKIP() << "this sandglass was built without MPI (-DSANDGLASS_MPI=OFF, or no libopenmpi-dev): it refuses mpirun";
#endif
  if (test::run_shell("command -v mpirun").code != 0)
    GTEST_SKIP() << "mpirun not found (Debian: openmpi-bin and libopenmpi-dev; tools/bootstrap.sh installs them)";
  const std::string dir = test::fresh_temp_dir("study_mpi");
  const std::string scene = write_scene(dir, "hopper.toml", test::study_hopper());
  const std::string args = "study " + scene + " --outlet 3d,4d --seeds 2 --time 0.85 --backend cpu ";
  const test::CliResult one = test::run_sandglass(args + "--threads 2 --out " + dir + "/one");
  ASSERT_EQ(one.code, 0) << one.output;
  // The 4 replicas split by grains: 2 ranks of 1 thread each.
  const test::CliResult two = test::run_shell(mpirun(2) + test::cli_path() + " " + args + "--threads 1 --out " + dir +
                                              "/two");
  ASSERT_EQ(two.code, 0) << two.output;
  EXPECT_NE(two.output.find("1 threads per rank, 2 MPI ranks"), std::string::npos) << two.output;
  // Rank 0 alone speaks.
  EXPECT_EQ(two.output.find("outlet       outlet_3d"), two.output.rfind("outlet       outlet_3d")) << two.output;
  for (const char* f :
       {"study.csv", "profiles.csv", "centerline.csv", "outlet_3d/fields.csv", "outlet_4d/arch.csv",
        "outlet_4d/arch_band.csv", "outlet_3d/seed_2/timeseries.csv", "outlet_4d/seed_1/particles_final.csv"}) {
    const std::string a = test::read_text(dir + "/one/" + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, test::read_text(dir + "/two/" + f)) << f;
  }
  const nlohmann::json s1 = nlohmann::json::parse(test::read_text(dir + "/one/study.json"));
  const nlohmann::json s2 = nlohmann::json::parse(test::read_text(dir + "/two/study.json"));
  EXPECT_EQ(s1["mpi_ranks"].get<int>(), 1);
  EXPECT_EQ(s2["mpi_ranks"].get<int>(), 2);
  EXPECT_EQ(s1["outlets"], s2["outlets"]);
  EXPECT_EQ(s1["fits"], s2["fits"]);
  // Every replica's own summary numbers it within the whole study, whichever rank ran it.
  const nlohmann::json last = nlohmann::json::parse(test::read_text(dir + "/two/outlet_4d/seed_2/summary.json"));
  EXPECT_EQ(last["replica"].get<int>(), 3) << last.dump(2);
  EXPECT_EQ(last["replicas"].get<int>(), 4) << last.dump(2);

  // A bad flag fails on every rank alike and is reported once.
  const test::CliResult bad = test::run_shell(mpirun(2) + test::cli_path() + " " + args + "--first-seed x --out " +
                                              dir + "/bad");
  EXPECT_NE(bad.code, 0) << bad.output;
  const std::string says = "--first-seed x: give a whole number";
  EXPECT_NE(bad.output.find(says), std::string::npos) << bad.output;
  EXPECT_EQ(bad.output.find(says), bad.output.rfind(says)) << bad.output;
}

}  // namespace
}  // namespace sg
