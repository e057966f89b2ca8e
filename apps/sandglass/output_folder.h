// The output folder of `sandglass run` before the first step: what a killed run left is cleaned up, and
// the files of an earlier run are not mixed with the new run's (refused, or cleared with --overwrite).
#pragma once

#include <string>
#include <vector>

namespace sg::app {

// The files and folders of DIR that an earlier run wrote there (summary.json, timeseries.csv, the
// statistics files, snapshots/, replica_NNN/, checkpoint.sgc, ...), by name; empty if none.
std::vector<std::string> earlier_run_outputs(const std::string& dir);

// Removes what a killed run leaves in `dir`: AtomicFile's `*.tmp.<pid>` files (of no live process),
// in it, snapshots/ and replica_NNN/ (and their snapshots/). Returns how many were removed.
int remove_stale_temporaries(const std::string& dir);

// Before a run writes into `dir` (which it has locked): removes stale temporaries (saying so on
// stderr); then, unless `resuming`, an earlier run's outputs are refused with std::runtime_error
// naming them, or removed with `overwrite` (other files in `dir` are left alone).
void prepare_output_folder(const std::string& dir, bool overwrite, bool resuming);

}  // namespace sg::app
