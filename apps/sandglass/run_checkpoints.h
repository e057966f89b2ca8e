// `sandglass run`'s checkpoints (core/sim/checkpoint.h): what a run records to be made again, when it
// writes DIR/checkpoint.sgc, and the two ways to start from one:
//   --resume DIR   the same run, continued from its last checkpoint, bit for bit (same backend,
//                  precision and build; any thread count on the CPU);
//   --from FILE    a new run from a saved state (a settled fill) with overrides: --outlet, --seed
//                  (the recycling's draws; the fill is the saved one), --time, --backend, --out.
#pragma once

#include <cstdint>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "apps/sandglass/commands.h"
#include "core/scene/scene_loader.h"
#include "core/sim/checkpoint.h"

namespace sg::app {

// What a run starts from, once --resume or --from is resolved.
struct RunStart {
  RunArgs args;                                   // the flags the run goes on with
  LoadedScene loaded;                             // the scene with every override applied
  std::string scene_text, scene_source;           // as the checkpoints record them
  std::optional<Checkpoint> checkpoint;           // --resume and --from
  bool resume = false;                            // --resume: restore all; --from: Simulation::continue_from
  bool refill = true;                             // --seed fills the hopper again (false: it seeds the recycling only)
  std::string out;                                // the output folder
  std::chrono::steady_clock::time_point started;  // when this process began the run (prepare_run)
  std::string run_id;                             // the run's identity (run_identity.h): kept by --resume
  bool complete = false;     // --resume of a folder whose run completed (its summary.json): nothing to do
  double complete_time = 0;  // s, that run's end
};

// A --seed: decimal digits, at most 19 (so that it fits 64 bits), else kSeedRule says what to give.
bool is_seed_text(const std::string& text);
inline constexpr const char* kSeedRule = "give a whole number from 0 to 9999999999999999999";

// Loads the scene (or the checkpoint's), checks the flags that go together, applies the overrides.
RunStart prepare_run(const RunArgs& given);

// Restores (--resume) or continues from (--from) the checkpoint into `sim` and `outputs`, if any.
void start_from_checkpoint(const RunStart& start, Simulation& sim, const std::vector<RunOutput*>& outputs);

class RunCheckpoints;
// The lines of a run's start that --resume and --from add, and where its checkpoints go.
void print_start(const RunStart& rs, Simulation& sim, const RunCheckpoints& checkpoints);
// The `done` line's steps: "N steps", or "N steps (steps A to B)" for a run that started at step A > 0.
std::string steps_run(std::uint64_t first_step, std::uint64_t last_step);

class RunCheckpoints {
 public:
  RunCheckpoints(const RunStart& start, Simulation& sim, std::vector<const RunOutput*> outputs);
  // At the end of each slice of the run (Simulation::run's at_slice_end): writes the checkpoint due at
  // this simulated time, if any, and returns the simulated time of the next (s; +inf: none), at which
  // the run ends a slice, so that checkpoints in simulated seconds come at the times asked.
  double at_slice_end();
  // Between slices of the run (the progress callback): writes a checkpoint when one is due by wall time.
  void poll();
  // Writes one now, unless the cadence is "off" and `always` is false or the backend writes none; true
  // when written. A checkpoint that cannot be written is a warning on stderr naming the file and the
  // free space of its file system: the run goes on.
  bool write(bool always);
  // At the end of a completed run: the last checkpoint, of the end state. Where none can be written
  // (cadence "off", a full disk), an older checkpoint.sgc in the folder is removed, so that nothing
  // resumes from a moment before the finished outputs.
  void write_final();
  int written() const { return written_; }
  double last_written_time() const { return last_written_time_; }  // s, -1: none written
  const std::string& path() const { return path_; }
  // Wall time of the run so far, over every process that ran it (a resumed run adds its own), s.
  double wall_seconds() const;
  std::string cadence() const;  // "every 5 min wall", or why there are none

 private:
  double next_simulated_after(double now) const;  // the next due time in simulated seconds, s
  CheckpointRecipe recipe_;
  CheckpointCadence cadence_;
  bool supported_ = false;  // the backend writes checkpoints
  Simulation& sim_;
  std::vector<const RunOutput*> outputs_;
  std::string path_;
  double next_simulated_ = 0;  // s
  std::chrono::steady_clock::time_point last_wall_, started_;
  double wall_before_ = 0;  // s, of the processes before this one
  int written_ = 0;
  double last_written_time_ = -1;  // s
};

}  // namespace sg::app
