// A run's checkpoint file (DIR/checkpoint.sgc): all a run needs to continue bit for bit after a kill
// (`sandglass run --resume DIR`) or to start a new run from a saved fill (`sandglass run --from FILE`).
//
// Layout: the magic "SGCHECKPOINT", a format number, the payload's length and its FNV-1a 64 hash,
// then the payload (core/io/byte_stream.h): the build that wrote it (sandglass_version()), the scene
// text with its source name, the run's flags as the app records them, the step and time, then the
// Simulation's state and the outputs' state, each a section of its own. The file is written
// atomically (core/io/atomic_file.h): a kill while writing leaves the last complete one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/sim/run_output.h"
#include "core/sim/simulation.h"

namespace sg {

// What made the run, so that it can be made again.
struct CheckpointRecipe {
  std::string build;         // sandglass_version() of the writer
  std::string scene_source;  // the scene's path as given, or "<embedded hopper_default.toml>"
  std::string scene_text;    // the scene file's text as it was loaded
  std::string run_flags;     // the run's flags, "key=value" lines (apps/sandglass keeps the keys)
  std::uint64_t step = 0;    // the step the state is of
  double time = 0;           // s
  double wall_seconds = 0;   // wall time the run had taken up to the checkpoint, over every process, s
};

struct Checkpoint {
  std::string path;  // the file it was read from
  CheckpointRecipe recipe;
  std::string simulation_state;  // Simulation::save_state()
  std::string output_state;      // each RunOutput::save_state(), in replica order
};

// The file name inside a run's folder.
inline const char* checkpoint_file_name() { return "checkpoint.sgc"; }

// Writes `sim` and `outputs` (one per replica, in order; may be empty) with `recipe` (its step and
// time are taken from `sim`) to `path`, atomically. Throws std::runtime_error naming the path when it
// cannot be written or the backend writes no checkpoints.
void write_checkpoint(const std::string& path, CheckpointRecipe recipe, Simulation& sim,
                      const std::vector<const RunOutput*>& outputs);

// Reads and checks a checkpoint file: std::runtime_error naming the path when it is missing, not a
// checkpoint, of another format, cut short or corrupt (hash), or of another build than this one
// (the message names both builds).
Checkpoint read_checkpoint(const std::string& path);

// Restores `sim` and `outputs` (as many as were saved) from `c`; std::runtime_error naming the file
// when the state does not fit them (another scene, backend or replica count).
void restore_checkpoint(const Checkpoint& c, Simulation& sim, const std::vector<RunOutput*>& outputs);

}  // namespace sg
