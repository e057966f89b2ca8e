// A run's checkpoint file (DIR/checkpoint.sgc): all a run needs to continue bit for bit after a kill
// (`sandglass run --resume DIR`) or to start a new run from a saved fill (`sandglass run --from FILE`).
//
// Layout: the magic "SGCHECKPOINT", a format number, the payload's length and its FNV-1a 64 hash,
// then the payload (core/io/byte_stream.h): the build that wrote it (sandglass_version()), the scene
// text with its source name, the run's flags as the app records them, the run's identity, the step,
// time and time step, then the Simulation's state and the outputs' state, each a section of its own.
// The file is written atomically (core/io/atomic_file.h): a kill while writing leaves the last
// complete one.
//
// Reading trusts nothing of the file: it must be a regular file (not a link to /dev/zero, a FIFO or
// a folder), every read is bounded by the header's length, which must be the file's size, and the
// hash is only the first check: the step, time and time step must agree with each other and with
// the Simulation's state (read_checkpoint), then with the scene and the state restored into
// (restore_checkpoint), so that an edited checkpoint whose hash was recomputed is refused too.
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
  std::string run_id;        // the run's identity, also in its summary.json (16 hex digits; apps/sandglass)
  std::uint64_t step = 0;    // the step the state is of
  double time = 0;           // s, step × dt
  double dt = 0;             // the time step, s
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

// Writes `sim` and `outputs` (one per replica, in order; may be empty) with `recipe` (its step, time
// and dt are taken from `sim`) to `path`, atomically. Throws std::runtime_error naming the path when it
// cannot be written or the backend writes no checkpoints.
void write_checkpoint(const std::string& path, CheckpointRecipe recipe, Simulation& sim,
                      const std::vector<const RunOutput*>& outputs);

// Reads and checks a checkpoint file: std::runtime_error naming the path when it is missing, not a
// regular file, not a checkpoint, of another format, cut short or padded, corrupt (hash), of another
// build than this one (the message names both builds), or when its step, time and dt disagree.
Checkpoint read_checkpoint(const std::string& path);
// The same of the file's bytes (`path` names them in messages).
Checkpoint read_checkpoint_bytes(const std::string& bytes, const std::string& path);

// The file's bytes of `c` (header and payload), as write_checkpoint() writes them.
std::string checkpoint_bytes(const Checkpoint& c);

// Sets the header's payload length and hash of the checkpoint file bytes `bytes` (at least the header
// long) to those of its payload: what an edit of the payload needs to pass the hash (the tests and the
// fuzz target edit checkpoints so, to reach the checks behind the hash).
void seal_checkpoint(std::string& bytes);

// Restores `sim` and `outputs` (as many as were saved) from `c`; std::runtime_error naming the file
// when the state does not fit them: another scene, backend or replica count, a time step other than
// the scene's, a time past the scene's end, or records that do not agree with the step.
void restore_checkpoint(const Checkpoint& c, Simulation& sim, const std::vector<RunOutput*>& outputs);

}  // namespace sg
