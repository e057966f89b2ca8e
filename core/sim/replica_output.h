// The files of a run of several replicas (docs/outputs: "Replicas"):
//   DIR/replica_NNN/   each replica's usual files (RunOutput), its summary.json naming its index
//   DIR/replicas.csv   one row per replica: index, seed, overrides, status (completed, interrupted or
//                      unstable), flow rate ± error, steady state, arch heights, health
//   DIR/summary.json   the run (status: completed, or interrupted by a signal; backend, steps, wall
//                      time, particle-steps/s) and, per group of replicas
//                      with the same outlet width and grain count, mean ± standard error over them
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/sim/run_output.h"
#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"

namespace sg {

// "replica_007".
std::string replica_dir_name(int r);

// Mean ± standard error of the mean over samples (n = samples used; error 0 for fewer than two).
struct EnsembleMean {
  double mean = 0, error = 0;
  int n = 0;
};
EnsembleMean ensemble_mean(const std::vector<double>& samples);

std::string replicas_csv(const std::vector<RunSummary>& replicas);
// The run-level summary.json of a replica run; `run` holds the whole run's counters (replica 0's
// summary, whose steps, wall time and particle-steps are the run's).
std::string ensemble_json(const RunSummary& run, const std::vector<RunSummary>& replicas);

class ReplicaRunOutput {
 public:
  // Creates DIR and every DIR/replica_NNN with its RunOutput (snapshots hooked into `sim`; `resuming`
  // as for RunOutput).
  ReplicaRunOutput(const std::string& dir, Simulation& sim, bool snapshots, bool resuming = false);
  // Each replica's RunOutput, in order (for checkpoints).
  std::vector<RunOutput*> outputs();
  // Every replica's files, replicas.csv and the ensemble summary.json.
  void write_final(const std::vector<RunSummary>& replicas);
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::unique_ptr<RunOutput>> outputs_;
};

}  // namespace sg
