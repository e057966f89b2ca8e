// The output folder of `sandglass run`, `study` and `sweep` before their first step: what a killed
// command left is cleaned up, and the files of an earlier command (any of the three) are not mixed with
// the new one's (refused, naming them and the command that wrote them, or cleared with --overwrite).
#pragma once

#include <string>
#include <vector>

namespace sg::app {

// The files and folders of DIR that `run`, `study` or `sweep` writes there, by name and sorted:
//   run     summary.json, timeseries.csv, particles_final.csv, fields.csv, arch.csv, centerline.csv,
//           snapshots.pvd, snapshots/, particles_last_good.csv, instability.json, replicas.csv,
//           replica_NNN/, checkpoint.sgc
//   study   study.md, study.csv, study.json, profiles.csv, centerline.csv, replicas.csv, outlet_<W>d/,
//           checkpoint.sgc
//   sweep   sweep.csv, beverloo.csv, beverloo.json, outlet_<W>d/, checkpoint.sgc
// Empty if none. Other files (the user's own) are not listed.
std::vector<std::string> earlier_outputs(const std::string& dir);

// Which command wrote `outputs` (names from earlier_outputs of `dir`): "run", "study", "sweep", the
// ones found joined by " and ", or "command" when nothing but a checkpoint tells.
std::string earlier_command(const std::string& dir, const std::vector<std::string>& outputs);

// Removes what a killed command leaves in `dir`: AtomicFile's `*.tmp.<pid>` files (of no live
// process), in it and in its output folders (snapshots/, replica_NNN/, outlet_*/ and the folders in
// those). Returns how many were removed.
int remove_stale_temporaries(const std::string& dir);

// Before `command` ("run", "study" or "sweep") writes into `dir` (which it has locked): removes stale
// temporaries (saying so on stderr); then, unless `resuming`, earlier outputs of any command are
// refused with std::runtime_error naming them, or removed with `overwrite` (other files in `dir` are
// left alone).
void prepare_output_folder(const std::string& dir, const std::string& command, bool overwrite, bool resuming);

}  // namespace sg::app
