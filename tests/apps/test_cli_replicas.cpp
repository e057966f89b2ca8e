// `sandglass run` of several replicas: --replicas N and the scene's [replicas] table, the files per
// replica, replicas.csv and the ensemble summary, and what a refused replica count says.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.h"
#include "support/scene_samples.h"
#include "support/signal_runs.h"

namespace sg {
namespace {

// The 60-grain test hopper, opening at 0.05 s, with a flow-rate window from 0.1 s.
std::string hopper_scene() {
  std::string text = test::edited(test::kNamedHopper, "outlet_width = 0.012",
                                  "outlet_width = 0.012\nsettle_time = 0.05");
  return text + "\n[flow]\nsteady_after = 0.05\n";
}

TEST(CliReplicas, ReplicasFlagWritesEachReplicaAndTheEnsemble) {
  const std::string dir = test::fresh_temp_dir("cli_replicas");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/hopper.toml") << hopper_scene() << "\n[replicas]\noutlet_width = [0.012, 0.012, 0.016]\n";
  const std::string out = dir + "/out";
  const test::CliResult r = test::run_sandglass("run " + dir +
                                                "/hopper.toml --backend cpu --time 0.3 --seed 40 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("replicas     3 (180 grains in all): seeds 40, 41, 42"), std::string::npos) << r.output;
  for (const char* d : {"replica_000", "replica_001", "replica_002"})
    for (const char* f : {"summary.json", "timeseries.csv", "particles_final.csv", "fields.csv", "arch.csv"})
      EXPECT_FALSE(test::read_text(out + "/" + d + "/" + f).empty()) << d << "/" << f;
  const std::string csv = test::read_text(out + "/replicas.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;
  EXPECT_NE(csv.find("\n2,42,0.016,60,completed,"), std::string::npos) << csv;
  const nlohmann::json one = nlohmann::json::parse(test::read_text(out + "/replica_001/summary.json"));
  EXPECT_EQ(one["replica"].get<int>(), 1);
  EXPECT_EQ(one["seed"].get<int>(), 41);
  EXPECT_EQ(one["status"].get<std::string>(), "completed");
  const nlohmann::json all = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(all["replicas"].get<int>(), 3);
  EXPECT_EQ(all["grains"].get<int>(), 180);
  ASSERT_EQ(all["groups"].size(), 2u) << "two outlet widths";
  const auto& g = all["groups"][0];
  EXPECT_DOUBLE_EQ(g["outlet_width_m"].get<double>(), 0.012);
  EXPECT_EQ(g["replica_indices"], nlohmann::json::array({0, 1}));
  // The ensemble mean is the mean of the two replicas' rates.
  const nlohmann::json r0 = nlohmann::json::parse(test::read_text(out + "/replica_000/summary.json"));
  const double w0 = r0["mean_flow_rate"]["kg_per_s"].get<double>(),
               w1 = one["mean_flow_rate"]["kg_per_s"].get<double>();
  ASSERT_TRUE(r0["mean_flow_rate"]["valid"].get<bool>());
  EXPECT_DOUBLE_EQ(g["flow_rate_kg_per_s"]["mean"].get<double>(), 0.5 * (w0 + w1));
  EXPECT_NEAR(g["flow_rate_kg_per_s"]["standard_error"].get<double>(), 0.5 * std::abs(w0 - w1), 1e-12);
  // Replica 1 alone, with its seed, writes the same final state.
  const std::string alone = dir + "/alone";
  std::ofstream(dir + "/alone.toml") << hopper_scene();
  const test::CliResult a = test::run_sandglass("run " + dir +
                                                "/alone.toml --backend cpu --time 0.3 --seed 41 --no-snapshots --out " +
                                                alone);
  ASSERT_EQ(a.code, 0) << a.output;
  EXPECT_EQ(test::read_text(alone + "/particles_final.csv"), test::read_text(out + "/replica_001/particles_final.csv"));
}

// A replicas run stopped by SIGTERM says so in the run-level summary.json and in every replicas.csv row;
// resumed to its end, both say completed.
TEST(CliReplicas, AnInterruptedRunSaysSoAtTheTopAndInEveryRow) {
  const std::string dir = test::fresh_temp_dir("cli_replicas_interrupted");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/hopper.toml") << hopper_scene();
  const std::string out = dir + "/out";
  const test::CliResult r = test::run_and_signal("run " + dir + "/hopper.toml --backend cpu --threads 1 --replicas 2 " +
                                                     "--time 20 --no-snapshots --checkpoint-every 0.01 --out " + out,
                                                 out, 0.1, "-TERM");
  ASSERT_NE(r.output.find("exit=143"), std::string::npos) << r.output;
  const nlohmann::ordered_json all = nlohmann::ordered_json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(all["status"], "interrupted");
  EXPECT_EQ(all.begin().key(), "sandglass_version");
  EXPECT_EQ(std::next(all.begin()).key(), "status") << "at the top";
  const std::string csv = test::read_text(out + "/replicas.csv");
  std::size_t rows = 0;
  for (std::size_t at = csv.find(",60,interrupted,"); at != std::string::npos;
       at = csv.find(",60,interrupted,", at + 1))
    ++rows;
  EXPECT_EQ(rows, 2u) << csv;
  EXPECT_EQ(csv.find("completed"), std::string::npos) << csv;
}

TEST(CliReplicas, ACountTheListsDoNotHaveIsRefusedWithWhatToChange) {
  const std::string dir = test::fresh_temp_dir("cli_replicas_refused");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/hopper.toml") << hopper_scene() << "\n[replicas]\nseeds = [1, 2]\n";
  const test::CliResult r = test::run_sandglass("run " + dir + "/hopper.toml --backend cpu --replicas 3 --out " + dir +
                                                "/o");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.output.find("--replicas 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("replicas.seeds has 2 entries"), std::string::npos) << r.output;
  const test::CliResult m = test::run_sandglass("run --replicas 2 --movie " + dir + "/m.mp4 --out " + dir + "/o2");
  EXPECT_NE(m.code, 0);
  EXPECT_NE(m.output.find("draw one hopper"), std::string::npos) << m.output;
}

}  // namespace
}  // namespace sg
