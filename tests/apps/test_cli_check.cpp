// `sandglass check` tells what `sandglass run` will do: the same checks for every replica (one function,
// core/sim/run_checks.h), the same exit code 2 for an invalid scene from both, the memory and the
// bytes a run writes, and flags refused before a run writes anything.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/backend/backend.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

// `text` written as DIR/NAME in a fresh folder; returns the file's path.
std::string scene_file(const std::string& dir, const std::string& name, const std::string& text) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/" + name) << text;
  return dir + "/" + name;
}

TEST(CliCheck, ReplicasWhoseFillDoesNotFitAreRefusedByCheckAndRunAlike) {
  const std::string dir = test::fresh_temp_dir("check_replica_fill");
  const std::string scene = scene_file(dir, "hopper.toml",
                                       test::kNamedHopper + "\n[replicas]\ngrain_count = [60, 5000]\n");
  const test::CliResult check = test::run_sandglass("check " + scene);
  EXPECT_EQ(check.code, 2) << check.output;
  EXPECT_NE(check.output.find("replicas.grain_count: replica 1: grains.count = 5000 needs a rain column"),
            std::string::npos)
      << check.output;
  EXPECT_EQ(check.output.find("ok:"), std::string::npos) << check.output;
  const test::CliResult run = test::run_sandglass("run " + scene + " --backend cpu --out " + dir + "/out");
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find("replica 1: grains.count = 5000"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << "refused before the output folder is made";
}

TEST(CliCheck, ReplicasTooLargeForMemoryAreRefusedByCheck) {
  const std::string dir = test::fresh_temp_dir("check_replica_memory");
  const std::string big = scene_file(dir, "big.toml",
                                     test::kNamedHopper + "\n[replicas]\ngrain_count = [60, 200000000]\n");
  const test::CliResult r = test::run_sandglass("check " + big);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("2e+08 grains in 2 replicas need about"), std::string::npos) << r.output;
  // 65,536 one-grain replicas: their statistics grids, not their grains, fill the memory.
  const std::string many = scene_file(dir, "many.toml",
                                      test::edited(test::kNamedHopper, "count = 60", "count = 1") +
                                          "\n[replicas]\ncount = 65536\n");
  const test::CliResult m = test::run_shell("SANDGLASS_MEMORY_LIMIT=4G " + test::cli_path() + " check " + many);
  EXPECT_EQ(m.code, 2) << m.output;
  EXPECT_NE(m.output.find("6.55e+04 grains in 65536 replicas need about"), std::string::npos) << m.output;
}

TEST(CliCheck, AGrainInsideAWallIsAnInvalidSceneForRunToo) {
  const std::string dir = test::fresh_temp_dir("check_in_wall");
  const std::string scene = scene_file(dir, "in_wall.toml",
                                       test::edited(test::kParticles, "position = [0.02, 0.0, 0.01]",
                                                    "position = [0.02, 0.0, -0.001]"));
  const test::CliResult r = test::run_sandglass("run " + scene + " --backend cpu --out " + dir + "/out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("the grains as placed fail the run's first stability check"), std::string::npos) << r.output;
}

// What `check` prints as "outputs ≈ X MiB" for the scene in `path`.
double printed_output_mib(const std::string& path) {
  const test::CliResult r = test::run_sandglass("check " + path);
  const std::string head = "outputs      ≈ ";
  const std::size_t at = r.output.find(head);
  EXPECT_EQ(r.code, 0) << r.output;
  return at == std::string::npos ? -1 : std::atof(r.output.c_str() + at + head.size());
}

TEST(CliCheck, CheckPrintsTheBytesARunWritesAndTheRunWritesAboutThat) {
  const std::string dir = test::fresh_temp_dir("check_output_bytes");
  // 4 replicas of 300 grains for 0.1 s, a snapshot every 5 ms and a time-series row every ms.
  std::string text = test::edited(test::kNamedHopper, "end_time = 0.5", "end_time = 0.1");
  text = test::edited(text, "count = 60", "count = 300");
  text = test::edited(text, "height = 0.1", "height = 0.3");
  text += "\n[output]\nsnapshot_every = 0.005\ntimeseries_every = 0.001\n\n[replicas]\ncount = 4\n";
  const std::string scene = scene_file(dir, "hopper.toml", text);
  const double estimate = printed_output_mib(scene) * 1024 * 1024;
  const test::CliResult run = test::run_sandglass("run " + scene + " --backend cpu --threads 1 --out " + dir + "/out");
  ASSERT_EQ(run.code, 0) << run.output;
  double bytes = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir + "/out"))
    if (e.is_regular_file()) bytes += static_cast<double>(e.file_size());
  EXPECT_NEAR(estimate, bytes, 0.25 * bytes) << "estimated " << estimate << " B, written " << bytes << " B";
}

TEST(CliCheck, AMovieSizeTheEncoderRefusesIsRefusedBeforeTheRunTouchesItsFolder) {
  const std::string dir = test::fresh_temp_dir("check_movie_size");
  const test::CliResult r = test::run_sandglass("run " + test::source_dir() +
                                                "/tests/data/scenes/small_hopper.toml --time 0.01 --out " + dir +
                                                "/out --movie " + dir + "/m.mp4 --size 1921x1080");
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--movie"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("1921"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << "no folder, lock or snapshot left behind";
  const test::CliResult rep = test::run_sandglass("run " + test::source_dir() +
                                                  "/tests/data/scenes/small_hopper.toml --replicas 2 --out " + dir +
                                                  "/rep --frames " + dir + "/frames --every 0.01");
  EXPECT_EQ(rep.code, 1) << rep.output;
  EXPECT_NE(rep.output.find("frames and movies draw one hopper"), std::string::npos) << rep.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/rep"));
}

TEST(CliCheck, ABackendTheMachineCannotGiveIsRefusedBeforeTheRunTouchesItsFolder) {
  const std::string dir = test::fresh_temp_dir("check_backend_flags");
  const std::string scene = test::source_dir() + "/tests/data/scenes/small_hopper.toml";
  const test::CliResult cpu = test::run_sandglass("run " + scene + " --backend cpu --precision float --out " + dir);
  EXPECT_EQ(cpu.code, 1) << cpu.output;
  EXPECT_NE(cpu.output.find("--precision float: the CPU backend computes in double only"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir)) << "no folder or lock left behind";
  if (cuda_available(nullptr)) return;  // the rest needs a machine without a GPU
  const test::CliResult cuda = test::run_sandglass("run " + scene + " --backend cuda --out " + dir);
  EXPECT_EQ(cuda.code, 1) << cuda.output;
  EXPECT_NE(cuda.output.find("--backend cuda: not available"), std::string::npos) << cuda.output;
  EXPECT_FALSE(std::filesystem::exists(dir)) << "no folder or lock left behind";
}

TEST(CliCheck, AHopperInMillimetresIsWarnedAboutInCheckAndRun) {
  const std::string dir = test::fresh_temp_dir("check_millimetres");
  std::string mm = test::edited(test::kNamedHopper, "diameter = 0.004", "diameter = 4");
  mm = test::edited(mm, "width = 0.04", "width = 40");
  mm = test::edited(mm, "height = 0.1", "height = 100");
  mm = test::edited(mm, "outlet_width = 0.012", "outlet_width = 12");
  mm = test::edited(mm, "thickness = 0.012", "thickness = 12");
  const std::string scene = scene_file(dir, "mm.toml", mm);
  const test::CliResult r = test::run_sandglass("check " + scene);
  EXPECT_NE(r.output.find("mm.toml:" + std::to_string(test::line_of(mm, "diameter = 4")) +
                          ": grains.diameter: 4 m is outside 1e-05 … 0.5 m"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("lengths are in metres (4 mm is 0.004 m)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hopper.height: 100 m is above 50 m"), std::string::npos) << r.output;
  const test::CliResult run = test::run_sandglass("run " + scene + " --backend cpu --time 0.05 --no-snapshots --out " +
                                                  dir + "/out");
  EXPECT_NE(run.output.find("warning: " + scene + ":"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("grains.diameter: 4 m is outside"), std::string::npos) << run.output;
}

TEST(CliCheck, ControlCharactersInANameAreRefusedAndPrintedEscaped) {
  const std::string dir = test::fresh_temp_dir("check_control_name");
  for (const auto& [escape, shown] : std::vector<std::pair<std::string, std::string>>{
           {"\\u007f", "\\x7f"}, {"\\u0085", "\\u0085"}, {"\\u0000", "\\x00"}, {"\\u001b[2J", "\\x1b[2J"}}) {
    const std::string text = test::edited(test::kNamedHopper, "name = \"tiny_hopper\"", "name = \"a" + escape + "b\"");
    const test::CliResult r = test::run_sandglass("check " + scene_file(dir, "named.toml", text));
    EXPECT_EQ(r.code, 2) << escape << ": " << r.output;
    EXPECT_NE(r.output.find("named.toml:3: scene.name: \"a" + shown + "b\" cannot name the output folder"),
              std::string::npos)
        << escape << ": " << r.output;
    EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << "a raw ESC reached the terminal";
    EXPECT_EQ(r.output.find('\x7f'), std::string::npos) << "a raw DEL reached the terminal";
    EXPECT_EQ(r.output.find("\xc2\x85"), std::string::npos) << "a raw U+0085 reached the terminal";
  }
}

TEST(CliCheck, ArgumentCountErrorsExit114AsDocumented) {
  const test::CliResult r = test::run_sandglass("run --threads");
  EXPECT_EQ(r.code, 114) << r.output;
  const std::string cli = test::read_text(test::source_dir() + "/docs/cli.md");
  EXPECT_NE(cli.find("| 114 |"), std::string::npos) << "docs/cli.md lists every exit code";
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

TEST(CliCheck, TheDampedStepLimitSeparatesARunThatBlowsUpFromOneThatDoesNot) {
  const std::string dir = test::fresh_temp_dir("check_damped_step");
  std::string plastic = test::edited(test::kNamedHopper, "restitution = 0.5", "restitution = 0.001");
  plastic = test::edited(plastic, "restitution = 0.6", "restitution = 0.001");
  const std::string above = test::edited(plastic, "dt_fraction = 0.1", "dt_fraction = 0.2");
  const test::CliResult refused = test::run_sandglass("check " + scene_file(dir, "above.toml", above));
  EXPECT_EQ(refused.code, 2) << refused.output;
  // Run anyway, it blows up once the rain lands (t ≈ 0.012 s).
  const test::CliResult blown = test::run_sandglass(
      "run " +
      scene_file(dir, "unsafe.toml",
                 test::edited(above, "dt_fraction = 0.2", "dt_fraction = 0.2\nallow_unsafe_dt = true")) +
      " --backend cpu --threads 1 --time 0.1 --no-snapshots --out " + dir + "/unsafe");
  EXPECT_EQ(blown.code, 3) << blown.output;
  // Below the limit (0.0776 T_R) the same grains land and settle.
  const std::string below = scene_file(dir, "below.toml",
                                       test::edited(plastic, "dt_fraction = 0.1", "dt_fraction = 0.07"));
  EXPECT_EQ(test::run_sandglass("check " + below).code, 0);
  const test::CliResult fine = test::run_sandglass("run " + below +
                                                   " --backend cpu --threads 1 --time 0.1 --no-snapshots --out " + dir +
                                                   "/below");
  EXPECT_EQ(fine.code, 0) << fine.output;
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

TEST(CliCheck, ARunWhoseFilesCannotFitOnTheDiskIsRefusedBeforeItStarts) {
  // 2e5 grains, 1e5 snapshots: about 2 TB of snapshots.
  const std::string dir = test::fresh_temp_dir("check_disk_space");
  std::string text = test::edited(test::kNamedHopper, "count = 60", "count = 200000");
  text = test::edited(test::edited(text, "height = 0.1", "height = 10"), "width = 0.04", "width = 0.4");
  text = test::edited(text, "end_time = 0.5", "end_time = 1e4");
  text += "\n[output]\nsnapshot_every = 0.1\n\n[stability]\nenabled = false\n";
  const std::string scene = scene_file(dir, "huge.toml", text);
  const test::CliResult r = test::run_sandglass("run " + scene + " --backend cpu --out " + dir + "/out");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find(dir + "/out: the run would write about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--no-snapshots"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

}  // namespace
}  // namespace sg
