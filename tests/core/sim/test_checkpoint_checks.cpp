// What read_checkpoint and restore_checkpoint (core/sim/checkpoint.h) refuse beyond a wrong hash: a file
// that is not a regular file (a link to /dev/zero, a FIFO, a folder) before a byte of it is read, and a
// checkpoint edited with its hash recomputed: its step, time or time step changed, or its records and
// snapshot list made to disagree with its state.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <string>

#include "core/io/atomic_file.h"
#include "core/io/byte_stream.h"
#include "core/sim/checkpoint.h"
#include "support/checkpoint_runs.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

BackendOptions one_thread() {
  BackendOptions o;
  o.threads = 1;
  return o;
}

class CheckpointChecks : public test::TempDirTest {
 protected:
  // A checkpoint of the test hopper at t = 0.06 s (outlet open), with its output's snapshot list.
  void SetUp() override {
    TempDirTest::SetUp();
    scene_ = test::checkpoint_hopper("recycle", false);
    scene_.snapshot_every = 0.02;  // s: snapshots at 0, 0.02, 0.04 and 0.06 s
    Simulation sim(test::scenes_of(scene_), "cpu", one_thread());
    RunOutput out(path("run"), sim, true);
    sim.run_until(0.06);
    write_checkpoint(path("good.sgc"), test::test_recipe("threads=1\n"), sim, {&out});
    good_ = read_checkpoint(path("good.sgc"));
  }

  // What reading `c` (written with its hash recomputed) and restoring it into a fresh run of the
  // scene says: "restored" when both pass.
  std::string outcome(const Checkpoint& c) {
    write_file_atomically(path("edited.sgc"), checkpoint_bytes(c));
    try {
      const Checkpoint back = read_checkpoint(path("edited.sgc"));
      Simulation sim(test::scenes_of(scene_), "cpu", one_thread());
      RunOutput out(path("again"), sim, true, 0, true);
      restore_checkpoint(back, sim, {&out});
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "restored";
  }

  std::string edited(const std::function<void(Checkpoint&)>& edit) {
    Checkpoint c = good_;
    edit(c);
    return outcome(c);
  }

  Scene scene_;
  Checkpoint good_;
};

TEST_F(CheckpointChecks, OnlyARegularFileIsRead) {
  std::filesystem::create_symlink("/dev/zero", path("zero.sgc"));
  std::string why;
  try {
    read_checkpoint(path("zero.sgc"));
  } catch (const std::runtime_error& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("is a character device, not a checkpoint file"), std::string::npos) << why;
  ASSERT_EQ(::mkfifo(path("fifo.sgc").c_str(), 0600), 0);
  try {
    read_checkpoint(path("fifo.sgc"));  // must not wait for a writer
  } catch (const std::runtime_error& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("is a FIFO"), std::string::npos) << why;
  std::filesystem::create_symlink(path("good.sgc"), path("link.sgc"));  // a link to a checkpoint is one
  EXPECT_EQ(read_checkpoint(path("link.sgc")).recipe.step, good_.recipe.step);
}

TEST_F(CheckpointChecks, AHeaderLongerThanTheFileIsRefusedWithoutReadingOn) {
  std::string bytes;
  ASSERT_TRUE(read_whole_file(path("good.sgc"), bytes));
  const std::uint64_t huge = 1ULL << 60;
  std::memcpy(&bytes[16], &huge, sizeof huge);  // the payload length, after the magic and format
  write_file_atomically(path("huge.sgc"), bytes);
  std::string why;
  try {
    read_checkpoint(path("huge.sgc"));
  } catch (const std::runtime_error& e) {
    why = e.what();
  }
  EXPECT_NE(why.find("cut short or padded (" + std::to_string(bytes.size()) + " bytes"), std::string::npos) << why;
}

TEST_F(CheckpointChecks, TheUneditedCheckpointIsRestored) { EXPECT_EQ(outcome(good_), "restored"); }

TEST_F(CheckpointChecks, AnEditedStepTimeOrTimeStepIsRefused) {
  const double dt = good_.recipe.dt;
  std::string why = edited([](Checkpoint& c) { c.recipe.step += 1; });
  EXPECT_NE(why.find("is not its step"), std::string::npos) << why;
  why = edited([](Checkpoint& c) { c.recipe.time += 0.01; });
  EXPECT_NE(why.find("is not its step"), std::string::npos) << why;
  why = edited([&](Checkpoint& c) { c.recipe.step += 100, c.recipe.time = static_cast<double>(c.recipe.step) * dt; });
  EXPECT_NE(why.find("its state step"), std::string::npos) << why;
  why = edited([](Checkpoint& c) {
    c.recipe.dt *= 2, c.recipe.time = static_cast<double>(c.recipe.step) * c.recipe.dt;
  });
  EXPECT_NE(why.find("is not its scene's"), std::string::npos) << why;
  // The step in the state and the header both changed: the backend's clock still tells.
  why = edited([&](Checkpoint& c) {
    c.recipe.step += 100, c.recipe.time = static_cast<double>(c.recipe.step) * dt;
    std::memcpy(&c.simulation_state[4], &c.recipe.step, sizeof c.recipe.step);
  });
  EXPECT_NE(why.find("the checkpoint's backend is at t ="), std::string::npos) << why;
  why = edited([](Checkpoint& c) { c.recipe.dt = -1; });
  EXPECT_NE(why.find("time step dt = -1"), std::string::npos) << why;
}

TEST_F(CheckpointChecks, RecordsOrSnapshotsThatDisagreeWithTheStateAreRefused) {
  // The output state: count, then per output: snapshots on, index, last time, list length, (time, file)...
  ByteReader in(good_.output_state, "test");
  std::uint64_t outputs = 0, listed = 0;
  bool snapshots = false;
  int index = 0;
  double last = 0;
  in.get(outputs), in.get(snapshots), in.get(index), in.get(last), in.get(listed);
  ASSERT_TRUE(snapshots);
  ASSERT_GE(listed, 1u);
  const std::size_t index_at = sizeof(std::uint64_t) + sizeof(bool);
  std::string why = edited([&](Checkpoint& c) {
    const int more = index + 1;
    std::memcpy(&c.output_state[index_at], &more, sizeof more);
  });
  EXPECT_NE(why.find("snapshots where its count says"), std::string::npos) << why;
  why = edited([&](Checkpoint& c) {
    const double later = last + 1.0;
    std::memcpy(&c.output_state[index_at + sizeof(int)], &later, sizeof later);
  });
  EXPECT_NE(why.find("the time of the last snapshot"), std::string::npos) << why;
  why = edited([&](Checkpoint& c) {
    const std::string name = "snapshots/snapshot_000000.vtu";
    c.output_state.replace(c.output_state.find(name), name.size(), "snapshots/../../../etc/xx.vtu");
  });
  EXPECT_NE(why.find("is not the one this run writes"), std::string::npos) << why;
}

}  // namespace
}  // namespace sg
