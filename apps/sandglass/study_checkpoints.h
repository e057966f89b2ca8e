// The checkpoints of `sandglass study` and `sandglass sweep`: the file of a run's (core/sim/checkpoint.h,
// DIR/checkpoint.sgc, written atomically), whose flags name the command ("command=study" or
// "command=sweep", then one "key=value" line per flag) so that `COMMAND --resume DIR` makes the same
// replicas again, restores them and goes on to the files of the command uninterrupted, bit for bit
// (same backend, precision and build; any thread count on the CPU). docs/checkpoints.md.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "core/scene/checkpoint_cadence.h"
#include "core/sim/checkpoint.h"

namespace sg::app {

using CommandFlags = std::map<std::string, std::string>;  // key → value, as recorded

// Wall time between two looks at the cadence (Simulation::run's progress interval), s: a checkpoint
// due by simulated time is written at most this late.
constexpr double kCheckpointPollSeconds = 0.1;

// "command=NAME\nkey=value\n..." (values hold no newline: every flag is checked before it is recorded).
std::string command_flags_text(const std::string& command, const CommandFlags& flags);

// What `sandglass COMMAND --resume DIR` continues from.
struct CommandResume {
  Checkpoint checkpoint;
  CommandFlags flags;  // the recorded flags, "command" left out

  // A recorded flag; std::runtime_error naming the checkpoint when it holds none.
  const std::string& flag(const std::string& key) const;
};

// Reads DIR/checkpoint.sgc and checks that `command` wrote it (a run's, or the other command's, is
// refused, naming the command that continues it). std::runtime_error naming the folder otherwise.
CommandResume read_command_checkpoint(const std::string& command, const std::string& dir);

// --overwrite, --resume DIR and --checkpoint-every of `command` ("study" or "sweep"); `given` is filled,
// once the command line is parsed, with the names of the flags it gives ("--outlet", "scene", ...).
void add_resume_options(CLI::App& cmd, const std::string& command, bool& overwrite, std::string& resume,
                        std::string& checkpoint_every, std::vector<std::string>& given);

// Throws "FLAG: --resume continues the COMMAND as it was started; ..." for the first of `given` other
// than --resume, --threads and --checkpoint-every (`scene` is the positional scene's value).
void refuse_changes_on_resume(const std::string& command, const std::vector<std::string>& given,
                              const std::string& scene);

// The scene file's text and its name as the checkpoints record it (`scene` empty: the embedded default
// scene); SceneError naming the file when it cannot be read.
void read_scene_text(const std::string& scene, std::string& text, std::string& source);

// The backend that runs, as --backend and --precision name it: "cpu", or "cuda" and "float"/"double"
// ("auto" would pick again on resume, perhaps another).
void backend_flags(const std::string& backend_name, std::string& backend, std::string& precision);

// The cadence of the scene's output.checkpoint_every, or of --checkpoint-every TEXT when not empty.
CheckpointCadence command_cadence(const CheckpointCadence& scene, const std::string& text);

class CommandCheckpoints {
 public:
  // `wall_before`: wall time of the processes before this one (a resumed command's), s.
  CommandCheckpoints(const std::string& out, std::string scene_source, std::string scene_text,
                     const CheckpointCadence& cadence, double wall_before);
  // The run to checkpoint from now on and the command's flags (a sweep attaches each outlet's run).
  void attach(Simulation& sim, std::vector<const RunOutput*> outputs, const std::string& flags);
  // Between slices of the run (the progress callback): writes a checkpoint when one is due.
  void poll();
  // Writes one now, unless the cadence is "off" and `always` is false, or the backend writes none. A
  // checkpoint that cannot be written is a warning on stderr: the command goes on.
  void write(bool always);
  const std::string& path() const { return path_; }
  std::string cadence() const;  // "every 5 min wall", or why there are none
  // Wall time of the command so far, over every process that ran it, s.
  double wall_seconds() const;

 private:
  CheckpointRecipe recipe_;
  CheckpointCadence cadence_;
  Simulation* sim_ = nullptr;
  std::vector<const RunOutput*> outputs_;
  std::string path_;
  double next_simulated_ = 0;  // s
  std::chrono::steady_clock::time_point last_wall_, started_;
  double wall_before_ = 0;  // s
};

}  // namespace sg::app
