// `sandglass ensemble`: the flow rate of a scene as the mean over several fills (seeds), with the
// seed-to-seed scatter, and the comparison of two such ensembles.
//
// One discharge is one chaotic trajectory: a change at round-off level (another backend, float instead
// of double, another summation order, even the step at which output falls due) gives another trajectory,
// and the rates of two trajectories differ by more than the block error of either. Comparing two codes or
// precisions therefore means comparing ensemble means, each with its standard error over seeds.
//
//   sandglass ensemble [--seeds N] [--first-seed S] [--jobs J] --out DIR -- [RUN_ARGS…]
//       runs `sandglass run RUN_ARGS --seed S --no-snapshots --overwrite --out DIR/seed-S` (log DIR/seed-S.log) for
//       N seeds (default 4, from S = 1), J at a time (default 1); writes DIR/ensemble.csv (one row per
//       seed: summary.json's mean_flow_rate over the scene's fixed window, its block error, the wall time)
//       and DIR/ensemble.txt (mean, scatter, standard error), and prints the latter.
//   sandglass ensemble --compare A/ensemble.csv B/ensemble.csv
//       (B − A) / A with its standard error from both ensembles, and how many standard errors that is.
//
// Everything it writes is under DIR, the two files atomically, mode 644.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sg::app {

struct EnsembleArgs {
  // Whole numbers, decimal digits only ("05" is 5): kept as text and checked by the command.
  std::string seeds = "4";            // --seeds N: runs, one per seed (at least 2)
  std::string first_seed = "1";       // --first-seed S: seeds S, S + 1, …
  std::string jobs = "1";             // --jobs J: runs at a time
  std::string out;                    // --out DIR (required unless --compare)
  std::vector<std::string> compare;   // --compare A.csv B.csv
  std::vector<std::string> run_args;  // after `--`: the arguments of every `sandglass run`
};

void add_ensemble_options(CLI::App& cmd, EnsembleArgs& args);
// Returns 0; throws std::runtime_error naming the flag, the file (and line) or the seed at fault.
int ensemble_command(const EnsembleArgs& args);

}  // namespace sg::app
