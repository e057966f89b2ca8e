// `sandglass run`'s checkpoints as a user meets them: a run killed (SIGKILL) at several moments and
// resumed with --resume writes the files of the run uninterrupted, bit for bit; Ctrl-C (SIGINT) ends
// with a checkpoint, every output so far and exit 130, and a second signal exits at once; --from starts
// a new run from a saved fill with another outlet; a folder in use or not writable is refused before
// any step; what a killed run leaves is cleaned up; an earlier run's files are never mixed with a new run's.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/checkpoint_runs.h"
#include "support/cli.h"
#include "support/gpu_skip.h"
#include "support/paths.h"
#include "support/signal_runs.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

std::string scene() { return test::source_dir() + "/tests/data/scenes/small_hopper.toml"; }

// The run's flags: 0.3 s of the 500-grain hopper (opens at 0.15 s), a checkpoint every 0.02 s.
std::string run_flags(const std::string& out, int threads, const std::string& backend = "cpu",
                      const std::string& time = "0.3") {
  return "run " + scene() + " --backend " + backend + " --time " + time + " --checkpoint-every 0.02 --threads " +
         std::to_string(threads) + " --out " + out;
}

// summary.json without what differs between two processes (wall times, threads, the resume).
nlohmann::json comparable_summary(const std::string& dir) {
  nlohmann::json j = nlohmann::json::parse(test::read_text(dir + "/summary.json"));
  for (const char* k :
       {"wall_seconds", "step_seconds", "particle_steps_per_second", "threads", "resumed_from_s", "run_id"})
    j.erase(k);
  return j;
}

void expect_same_outputs(const std::string& a, const std::string& b) {
  for (const char* f :
       {"timeseries.csv", "particles_final.csv", "fields.csv", "arch.csv", "centerline.csv", "snapshots.pvd"}) {
    const std::string x = test::read_text(a + "/" + f);
    EXPECT_FALSE(x.empty()) << a << "/" << f;
    EXPECT_TRUE(x == test::read_text(b + "/" + f)) << f << " differs between " << a << " and " << b;
  }
  int snapshots = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(a + "/snapshots")) {
    ++snapshots;
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(test::read_text(e.path().string()) == test::read_text(b + "/snapshots/" + name)) << name;
  }
  EXPECT_GE(snapshots, 3);
  EXPECT_EQ(comparable_summary(a), comparable_summary(b));
}

std::vector<std::string> temporaries(const std::string& dir) {
  std::vector<std::string> out;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.push_back(e.path().string());
  return out;
}

using test::run_and_signal;

class CliCheckpoint : public test::TempDirTest {};

// Simulated seconds of a run that is still running 0.2 s after its first checkpoint, which comes at
// t = 0.02 s, a few hundredths of a second in: the 0.3 s run lasts about a second on one core.
const char* const kLongRun = "1.0";

TEST_F(CliCheckpoint, ARunKilledAtSeveralMomentsAndResumedWritesTheUninterruptedFiles) {
  const std::string whole = path("whole");
  const test::CliResult r = test::run_sandglass(run_flags(whole, 2));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("checkpoint   " + whole + "/checkpoint.sgc, every 0.02 s simulated"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("ETA -"), std::string::npos) << r.output;  // the last report lands at or past the end
  int killed = 0;
  for (double delay : {0.0, 0.2, 0.4}) {
    const std::string out = path("killed_" + std::to_string(killed++));
    const test::CliResult k = run_and_signal(run_flags(out, 1), out, delay, "-9");
    ASSERT_TRUE(fs::exists(out + "/checkpoint.sgc")) << k.output;
    std::ofstream(out + "/timeseries.csv.tmp.999999") << "half a file";  // as a kill mid-write leaves
    const test::CliResult resumed = test::run_sandglass("run --resume " + out);
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("resumed      from " + out + "/checkpoint.sgc at t = "), std::string::npos)
        << resumed.output;
    EXPECT_NE(resumed.output.find("removed 1 temporary file"), std::string::npos) << resumed.output;
    EXPECT_TRUE(temporaries(out).empty());
    expect_same_outputs(whole, out);
  }
}

TEST_F(CliCheckpoint, OnTheGpuARunKilledAndResumedWritesTheUninterruptedFiles) {
  SKIP_WITHOUT_GPU();
  const std::string whole = path("whole");
  const test::CliResult r = test::run_sandglass(run_flags(whole, 2, "cuda"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("checkpoint   " + whole + "/checkpoint.sgc, every 0.02 s simulated"), std::string::npos)
      << r.output;
  const std::string out = path("killed");
  const test::CliResult k = run_and_signal(run_flags(out, 2, "cuda"), out, 0.0, "-9");
  ASSERT_TRUE(fs::exists(out + "/checkpoint.sgc")) << k.output;
  const test::CliResult resumed = test::run_sandglass("run --resume " + out);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  expect_same_outputs(whole, out);
}

TEST_F(CliCheckpoint, CtrlCWritesACheckpointAndTheOutputsSoFarAndExits130) {
  const std::string out = path("interrupted");
  const test::CliResult r = run_and_signal(run_flags(out, 1, "cpu", kLongRun), out, 0.2, "-INT");
  EXPECT_NE(r.output.find("exit=130"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("interrupted  at t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("continue with: sandglass run --resume " + out), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_LT(j["simulated_time_s"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(out + "/particles_final.csv"));
  EXPECT_TRUE(fs::exists(out + "/timeseries.csv"));
  EXPECT_TRUE(temporaries(out).empty());
  const test::CliResult resumed = test::run_sandglass("run --resume " + out + " --threads 2");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  const std::string whole = path("whole");
  ASSERT_EQ(test::run_sandglass(run_flags(whole, 2, "cpu", kLongRun)).code, 0);
  expect_same_outputs(whole, out);
  EXPECT_EQ(comparable_summary(out)["status"], "completed");
}

// A closed terminal or ssh session (SIGHUP) stops the run as SIGTERM does: checkpoint, outputs, exit
// 128 + 1; the run resumes from there.
TEST_F(CliCheckpoint, AHangUpWritesACheckpointAndTheOutputsSoFarAndExits129) {
  const std::string out = path("hung_up");
  const test::CliResult r = run_and_signal(run_flags(out, 1, "cpu", kLongRun), out, 0.2, "-HUP");
  EXPECT_NE(r.output.find("exit=129"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("continue with: sandglass run --resume " + out), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::read_text(out + "/summary.json"));
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_LT(j["simulated_time_s"].get<double>(), 1.0);
  const test::CliResult resumed = test::run_sandglass("run --resume " + out);
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed      from " + out + "/checkpoint.sgc at t = "), std::string::npos)
      << resumed.output;
}

TEST_F(CliCheckpoint, ASecondSignalExitsAtOnce) {
  const std::string out = path("twice");
  const test::CliResult r = run_and_signal(run_flags(out, 1, "cpu", kLongRun), out, 0.1, "-INT -TERM");
  // 128 + the signal handled first (both may be pending at once; the kernel picks the order).
  EXPECT_TRUE(r.output.find("exit=130") != std::string::npos || r.output.find("exit=143") != std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("second interrupt: exiting now"), std::string::npos) << r.output;
}

TEST_F(CliCheckpoint, FromASavedFillANewRunTakesItsOwnOutletAndSeed) {
  const std::string fill = path("fill");
  ASSERT_EQ(test::run_sandglass("run " + scene() + " --backend cpu --time 0.15 --no-snapshots --out " + fill).code, 0);
  const std::string wide = path("wide"), narrow = path("narrow");
  const test::CliResult w = test::run_sandglass("run --from " + fill + " --outlet 8d --seed 5 --time 0.3 --out " +
                                                wide);
  ASSERT_EQ(w.code, 0) << w.output;
  EXPECT_NE(w.output.find("started      from the state of " + fill + "/checkpoint.sgc at t = 0.1"), std::string::npos)
      << w.output;
  const test::CliResult n = test::run_sandglass("run --from " + fill + "/checkpoint.sgc --outlet 4d --time 0.3 --out " +
                                                narrow);
  ASSERT_EQ(n.code, 0) << n.output;
  // The done line counts this run's steps, from the fill's step on.
  const nlohmann::json jf = nlohmann::json::parse(test::read_text(fill + "/summary.json"));
  const long long fill_steps = jf["steps"].get<long long>(),
                  all_steps = nlohmann::json::parse(test::read_text(wide + "/summary.json"))["steps"].get<long long>();
  EXPECT_NE(w.output.find("done         " + std::to_string(all_steps - fill_steps) + " steps (steps " +
                          std::to_string(fill_steps) + " to " + std::to_string(all_steps) + ") in "),
            std::string::npos)
      << w.output;
  const nlohmann::json jw = nlohmann::json::parse(test::read_text(wide + "/summary.json"));
  const nlohmann::json jn = nlohmann::json::parse(test::read_text(narrow + "/summary.json"));
  EXPECT_EQ(jw["seed"], 5);
  EXPECT_EQ(jn["seed"], 11);  // the saved run's
  EXPECT_NEAR(jw["outlet_open_time_s"].get<double>(), 0.15, 1e-4);
  EXPECT_GT(jw["discharged_grains"].get<int>(), jn["discharged_grains"].get<int>());
  // The first time-series row is the saved fill's moment, not t = 0.
  const std::string ts = test::read_text(wide + "/timeseries.csv");
  EXPECT_NEAR(std::stod(ts.substr(ts.find('\n') + 1)), 0.15, 2e-5) << ts.substr(0, 200);
  // And a run --from is resumed like any other.
  const std::string again = path("again");
  const test::CliResult k = run_and_signal("run --from " + fill +
                                               " --outlet 8d --seed 5 --time 0.3 --checkpoint-every "
                                               "0.02 --out " +
                                               again,
                                           again, 0.3, "-9");
  ASSERT_EQ(test::run_sandglass("run --resume " + again).code, 0) << k.output;
  EXPECT_EQ(test::read_text(again + "/timeseries.csv"), ts);
  EXPECT_EQ(test::read_text(again + "/particles_final.csv"), test::read_text(wide + "/particles_final.csv"));
}

TEST_F(CliCheckpoint, WrongUsesAreRefusedWithWhatToDo) {
  const std::string fill = path("fill");
  ASSERT_EQ(test::run_sandglass("run " + scene() + " --backend cpu --time 0.02 --no-snapshots --out " + fill).code, 0);
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"run --resume " + fill + " --time 1", "--time: --resume continues the run as it was started"},
      {"run --resume " + fill + " --out x", "the outputs stay in the run's folder"},
      {"run --resume " + path("nowhere"), "not a folder"},
      {"run --resume " + path(""), "no checkpoint"},
      {"run --resume " + fill + " --from " + fill, "give --resume or --from, not both"},
      {"run " + scene() + " --outlet 6d", "--outlet: needs --from"},
      {"run --from " + fill + " " + scene(), "the run takes the checkpoint's scene"},
      {"run --from " + fill + " --time 0.01 --out " + path("early"), "not after the checkpoint's t = 0.02"},
      {"run --from " + fill + " --outlet 30d --out " + path("huge"), "narrower than the hopper"},
      {"run --from " + scene(), "not a Sandglass checkpoint"},
      {"run " + scene() + " --checkpoint-every 5parsecs --out " + path("c"),
       "--checkpoint-every 5parsecs: give simulated"},
  };
  for (const Case& c : cases) {
    const test::CliResult r = test::run_sandglass(c.args);
    EXPECT_EQ(r.code, 1) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST_F(CliCheckpoint, AFolderInUseOrNotWritableIsRefusedBeforeAnyStep) {
  const std::string out = path("busy");
  const test::CliResult r = test::run_shell("(" + test::cli_path() + " " + run_flags(out, 1, "cpu", kLongRun) +
                                            " > /dev/null 2>&1 & pid=$!; for i in $(seq 1 2000); do [ -f " + out +
                                            "/checkpoint.sgc ] && break; sleep 0.005; done; " + test::cli_path() + " " +
                                            run_flags(out, 1) + "; echo exit=$?; kill -9 $pid)");
  EXPECT_NE(r.output.find("exit=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is in use by another run (process "), std::string::npos) << r.output;
  const test::CliResult ro = test::run_sandglass("run " + scene() + " --backend cpu --no-snapshots --out /proc/self");
  EXPECT_EQ(ro.code, 1) << ro.output;
  EXPECT_NE(ro.output.find("cannot write into the output folder /proc/self"), std::string::npos) << ro.output;
  EXPECT_EQ(ro.output.find("progress"), std::string::npos) << ro.output;
}

TEST_F(CliCheckpoint, AnEarlierRunsOutputsAreRefusedUnlessOverwriteClearsThem) {
  const std::string out = path("again");
  ASSERT_EQ(test::run_sandglass("run " + scene() + " --backend cpu --time 0.3 --out " + out).code, 0);
  ASSERT_TRUE(fs::exists(out + "/arch.csv"));
  std::ofstream(out + "/notes.txt") << "the user's own";
  const std::string shorter = "run " + scene() + " --backend cpu --time 0.02 --out " + out;
  const test::CliResult refused = test::run_sandglass(shorter);
  EXPECT_EQ(refused.code, 1) << refused.output;
  EXPECT_NE(refused.output.find("holds the outputs of an earlier run (arch.csv, centerline.csv, checkpoint.sgc"),
            std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("give --overwrite to clear them first, --resume " + out), std::string::npos);
  const test::CliResult cleared = test::run_sandglass(shorter + " --overwrite");
  ASSERT_EQ(cleared.code, 0) << cleared.output;
  EXPECT_FALSE(fs::exists(out + "/arch.csv"));  // the statistics of the earlier run, which this one has none of
  EXPECT_FALSE(fs::exists(out + "/snapshots/snapshot_000003.vtu"));
  EXPECT_TRUE(fs::exists(out + "/snapshots/snapshot_000001.vtu"));
  EXPECT_EQ(test::read_text(out + "/notes.txt"), "the user's own");
}

}  // namespace
}  // namespace sg
