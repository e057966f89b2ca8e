// A finished run is never lost: a scene path that is not UTF-8 still gets every output; one output that
// cannot be written does not cost the others (and --resume writes it again); a completed run's folder
// resumes to "already complete" and is left as it is; a checkpoint of another run is refused; a
// checkpoint that a full disk refuses names the file and the space free; checkpoints in simulated
// seconds come at the times asked, without changing the run's bits.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/checkpoint_runs.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

namespace fs = std::filesystem;

std::string small_hopper() { return test::source_dir() + "/tests/data/scenes/small_hopper.toml"; }

// `time` s of the 500-grain hopper (opens at 0.15 s, statistics from 0.25 s) on one thread.
std::string run_of(const std::string& scene_path, const std::string& out, const std::string& time,
                   const std::string& more = "") {
  return "run '" + scene_path + "' --backend cpu --threads 1 --time " + time + " --out '" + out + "' " + more;
}

nlohmann::json summary_of(const std::string& dir) {
  return nlohmann::json::parse(test::read_text(dir + "/summary.json"));
}

// A time as the CLI prints it (%.6g).
std::string seconds(const nlohmann::json& t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", t.get<double>());
  return text;
}

class CliRunSafety : public test::TempDirTest {};

TEST_F(CliRunSafety, AScenePathThatIsNotUtf8GetsEveryOutput) {
  const std::string latin1 = path("sc\xe9ne.toml");
  fs::copy_file(small_hopper(), latin1);
  const std::string out = path("run");
  const test::CliResult r = test::run_sandglass(run_of(latin1, out, "0.3", "--no-snapshots"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("json.exception"), std::string::npos) << r.output;
  for (const char* f : {"summary.json", "fields.csv", "arch.csv", "centerline.csv", "particles_final.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f << "\n" << r.output;
  const nlohmann::json j = summary_of(out);
  EXPECT_EQ(j["scene_file"], path("sc\xef\xbf\xbdne.toml"));
  EXPECT_EQ(j["scene_file_bytes"], path("sc%E9ne.toml"));
  // A run of replicas writes its ensemble summary.json the same way.
  const std::string replicas = path("replicas");
  const test::CliResult rr = test::run_sandglass(run_of(latin1, replicas, "0.02", "--replicas 2 --no-snapshots"));
  ASSERT_EQ(rr.code, 0) << rr.output;
  EXPECT_TRUE(summary_of(replicas).contains("scene_file_bytes"));
  EXPECT_TRUE(summary_of(replicas + "/replica_001").contains("scene_file_bytes"));
  // And a study its study.json.
  const std::string study_scene = path("\xe9tude.toml");
  std::ofstream(study_scene) << test::study_hopper();
  const std::string study = path("study");
  const test::CliResult st = test::run_sandglass("study '" + study_scene +
                                                 "' --outlet 3d --seeds 1 --time 0.6 --backend cpu --threads 1 --out " +
                                                 study);
  ASSERT_EQ(st.code, 0) << st.output;
  const nlohmann::json sj = nlohmann::json::parse(test::read_text(study + "/study.json"));
  EXPECT_NE(sj["scene_file_bytes"].get<std::string>().find("%E9tude.toml"), std::string::npos) << sj.dump(1);
}

TEST_F(CliRunSafety, AnOutputThatCannotBeWrittenDoesNotCostTheOthers) {
  const std::string out = path("run");
  // Once the run is under way, a folder takes the place of fields.csv: that one file cannot be written.
  const test::CliResult r = test::run_shell(test::cli_path() + " " +
                                            run_of(small_hopper(), out, "0.3",
                                                   "--no-snapshots --checkpoint-every 0.02") +
                                            " > " + out + ".log 2>&1 & pid=$!; for i in $(seq 1 2000); do [ -f " + out +
                                            "/checkpoint.sgc ] && break; sleep 0.005; done; mkdir " + out +
                                            "/fields.csv; wait $pid; echo exit=$?; cat " + out + ".log");
  EXPECT_NE(r.output.find("exit=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("error: not written: cannot rename '" + out + "/fields.csv.tmp."), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("--resume " + out + "` writes them again"), std::string::npos) << r.output;
  for (const char* f : {"arch.csv", "centerline.csv", "particles_final.csv", "timeseries.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const nlohmann::json j = summary_of(out);
  EXPECT_EQ(j["status"], "completed");
  ASSERT_EQ(j["outputs_not_written"].size(), 1u) << j.dump(1);
  // Room made, --resume writes them from the checkpoint of the run's end.
  fs::remove(out + "/fields.csv");
  const test::CliResult again = test::run_sandglass("run --resume " + out);
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("done         0 steps"), std::string::npos) << again.output;
  EXPECT_TRUE(fs::is_regular_file(out + "/fields.csv"));
  EXPECT_FALSE(summary_of(out).contains("outputs_not_written"));
}

TEST_F(CliRunSafety, ACompletedRunResumesToAlreadyCompleteAndIsLeftAsItIs) {
  const std::string out = path("run");
  // Interrupted, resumed to its end with checkpoints off: the checkpoint of the interruption is stale.
  const test::CliResult k = test::run_and_signal(run_of(small_hopper(), out, "0.6", "--checkpoint-every 0.02"), out,
                                                 0.1, "-INT");
  ASSERT_NE(k.output.find("exit=130"), std::string::npos) << k.output;
  const test::CliResult done = test::run_sandglass("run --resume " + out + " --checkpoint-every off");
  ASSERT_EQ(done.code, 0) << done.output;
  EXPECT_NE(done.output.find("note: removed " + out + "/checkpoint.sgc"), std::string::npos) << done.output;
  const std::string summary = test::read_text(out + "/summary.json"), fields = test::read_text(out + "/fields.csv");
  EXPECT_EQ(summary_of(out)["status"], "completed");
  const test::CliResult again = test::run_sandglass("run --resume " + out);
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("complete     " + out +
                              " holds its run, finished at t = " + seconds(summary_of(out)["simulated_time_s"]) + " s"),
            std::string::npos)
      << again.output;
  EXPECT_EQ(test::read_text(out + "/summary.json"), summary);
  EXPECT_EQ(test::read_text(out + "/fields.csv"), fields);
  // A run that completed with its checkpoints on keeps the checkpoint of its end, and resumes to the same.
  const std::string other = path("other");
  ASSERT_EQ(test::run_sandglass(run_of(small_hopper(), other, "0.05", "--checkpoint-every 0.02")).code, 0);
  const std::string before = test::read_text(other + "/summary.json");
  const test::CliResult twice = test::run_sandglass("run --resume " + other);
  EXPECT_EQ(twice.code, 0) << twice.output;
  EXPECT_NE(twice.output.find("complete     "), std::string::npos) << twice.output;
  EXPECT_EQ(test::read_text(other + "/summary.json"), before);
  // --from says the moment the checkpoint holds: the run's end, with its step.
  const nlohmann::json s = summary_of(other);
  const test::CliResult from = test::run_sandglass("run --from " + other + " --time 0.06 --no-snapshots --out " +
                                                   path("from"));
  ASSERT_EQ(from.code, 0) << from.output;
  EXPECT_NE(from.output.find("started      from the state of " + other +
                             "/checkpoint.sgc at t = " + seconds(s["simulated_time_s"]) + " s (step " +
                             std::to_string(s["steps"].get<long long>()) + ";"),
            std::string::npos)
      << from.output;
}

TEST_F(CliRunSafety, ACheckpointOfAnotherRunIsRefusedNamingBoth) {
  const std::string hopper = path("hopper"), silo = path("silo");
  ASSERT_EQ(test::run_sandglass(run_of(small_hopper(), hopper, "0.02", "--no-snapshots")).code, 0);
  const std::string silo_scene = test::source_dir() + "/tests/data/scenes/small_silo.toml";
  ASSERT_EQ(test::run_sandglass(run_of(silo_scene, silo, "0.02", "--no-snapshots")).code, 0);
  const std::string before = test::read_text(silo + "/summary.json");
  fs::copy_file(hopper + "/checkpoint.sgc", silo + "/checkpoint.sgc", fs::copy_options::overwrite_existing);
  const test::CliResult r = test::run_sandglass("run --resume " + silo);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("is the checkpoint of another run than the outputs beside it: it holds scene small_hopper ("),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(silo + "/summary.json scene small_silo ("), std::string::npos) << r.output;
  EXPECT_EQ(test::read_text(silo + "/summary.json"), before);
}

TEST_F(CliRunSafety, CheckpointsInSimulatedSecondsComeAtTheTimesAskedWithTheSameBits) {
  const std::string every = path("every"), none = path("none");
  const test::CliResult r = test::run_sandglass(run_of(small_hopper(), every, "0.3",
                                                       "--no-snapshots --checkpoint-every 0.02"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("checkpoint   15 written to " + every +
                          "/checkpoint.sgc, the last at t = " + seconds(summary_of(every)["simulated_time_s"]) + " s"),
            std::string::npos)
      << r.output;
  ASSERT_EQ(test::run_sandglass(run_of(small_hopper(), none, "0.3", "--no-snapshots --checkpoint-every off")).code, 0);
  for (const char* f : {"timeseries.csv", "particles_final.csv", "fields.csv"})
    EXPECT_TRUE(test::read_text(every + "/" + f) == test::read_text(none + "/" + f)) << f;
}

// The checkpoint does not fit a file system that fills up once the run has started (a 2 MB tmpfs mounted
// in a user and mount namespace of its own, no root needed where unprivileged user namespaces are
// allowed, filled as soon as the run holds its folder's lock: after the run's check that its files fit,
// before its first checkpoint).
TEST_F(CliRunSafety, ACheckpointThatAFullDiskRefusesNamesTheFileAndTheFreeSpace) {
  const std::string mnt = path("small");
  fs::create_directories(mnt);
  const test::CliResult probe = test::run_shell("unshare -rm sh -c 'mount -t tmpfs -o size=64k tmpfs " + mnt +
                                                " && echo mounted' 2>&1");
  if (probe.output.find("mounted") == std::string::npos)
    GTEST_SKIP() << "cannot mount a small tmpfs here (unshare -rm mount -t tmpfs): " << probe.output;
  const std::string out = mnt + "/run";
  const test::CliResult r =
      test::run_shell("unshare -rm sh -c 'mount -t tmpfs -o size=2m tmpfs " + mnt + " && { " + test::cli_path() + " " +
                      run_of(small_hopper(), out, "0.02", "--no-snapshots --checkpoint-every 0.01") +
                      " & pid=$!; while kill -0 $pid 2>/dev/null && [ ! -e " + out +
                      "/.sandglass.lock ]; do sleep 0.001; done; head -c 4M /dev/zero > " + mnt +
                      "/filler 2>/dev/null; wait $pid; echo exit=$?; }' 2>&1");
  EXPECT_NE(r.output.find("warning: checkpoint not written: cannot write '" + out +
                          "/checkpoint.sgc': No space left on device ("),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(" to write, "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" free on the file system of " + out + ")"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("I/O error"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace sg
