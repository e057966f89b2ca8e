// Which run a folder holds, so that a checkpoint is only ever continued into its own run's folder.
// Every run gets an identity when it starts (new_run_id(); a --from run gets a new one); its
// checkpoints (core/sim/checkpoint.h) and its summary.json ("run_id") both record it, and a resumed
// run keeps it. A completed run's summary.json says "status": "completed".
#pragma once

#include <string>

#include "core/sim/checkpoint.h"

namespace sg::app {

// 16 hex digits from the clock, the process and a random device: unique enough to tell runs apart.
std::string new_run_id();

// What DIR/summary.json says of the run in DIR; `present` false when there is none.
struct FolderRun {
  bool present = false;
  std::string file;                               // DIR/summary.json
  std::string run_id, status, scene, scene_file;  // "" where the summary has none
  double simulated_time = -1;                     // s
  bool outputs_missing = false;                   // "outputs_not_written": some files failed
  bool completed() const { return status == "completed" && !outputs_missing; }
};
// Reads DIR/summary.json; std::runtime_error naming the file when it is there but cannot be read or is
// not a run's summary (no JSON library text in the message).
FolderRun read_folder_run(const std::string& dir);

// Refuses (std::runtime_error naming both) a checkpoint of another run than the folder's outputs.
// `scene_name` is the checkpoint's scene's name, for summaries without a run identity.
void refuse_other_run(const FolderRun& folder, const Checkpoint& c, const std::string& scene_name);

}  // namespace sg::app
