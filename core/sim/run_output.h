// Writes a run's files into its output folder, each atomically:
//   summary.json, timeseries.csv, particles_final.csv, snapshots/snapshot_NNNNNN.vtu + snapshots.pvd,
//   and with statistics fields.csv, arch.csv, centerline.csv.
// In a run of several replicas, one RunOutput per replica writes that replica's files into its own
// folder (core/sim/replica_output.h).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "core/io/vtu_writer.h"
#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"

namespace sg {

class RunOutput {
 public:
  // Creates the folder, hooks snapshot writing into `sim` and, unless `resuming`, writes the snapshot
  // of replica `replica` as it is now (t = 0, or the time a run from a checkpoint starts at). A
  // resuming output gets its snapshot list from restore_state() instead. Each snapshot carries the
  // grains' free-fall flags and the scene (core/sim/snapshot_scene.h), with `frame_speed_range` (m/s),
  // the colour range of the run's frames where it was given.
  RunOutput(const std::string& dir, Simulation& sim, bool snapshots, int replica = 0, bool resuming = false,
            std::optional<std::pair<double, double>> frame_speed_range = std::nullopt);

  // The snapshot list and count, for checkpoints: a resumed run appends to the same snapshots.pvd.
  void save_state(ByteWriter& out) const;
  void restore_state(ByteReader& in);

  // Rewritten whole at every snapshot and at the end, so it is always complete.
  void write_timeseries() const;
  // Also writes a last snapshot of the final state unless one was just written. A replica stopped by
  // a failed check gets particles_last_good.csv and instability.json instead of the final state. Each
  // file is written on its own, summary.json last (naming those that failed in outputs_not_written);
  // then OutputError (core/io/output_writes.h) lists every file that could not be written.
  void write_final(const RunSummary& summary);

  const std::string& dir() const { return dir_; }

 private:
  static std::string snapshot_file_name(int index);  // "snapshots/snapshot_NNNNNN.vtu"
  void write_snapshot(double time, const ParticleView& v);

  std::string dir_;
  Simulation& sim_;
  int replica_ = 0;
  PvdCollection pvd_;
  int snapshot_index_ = 0;
  bool snapshots_ = false;
  double last_snapshot_time_ = -1;                              // s
  std::optional<std::pair<double, double>> frame_speed_range_;  // m/s
};

std::string timeseries_csv(const std::vector<TimeSeriesRow>& rows);

// fields.csv, arch.csv and centerline.csv of time-averaged fields into `dir` (a run's, or the ensemble
// average of a study's seeds); `outlet_width` is D0, m.
void write_statistics_files(const std::string& dir, const FieldAccumulator& fields, const StatisticsSpec& spec,
                            double outlet_width);

}  // namespace sg
