// Every check a run makes of its scene before it allocates its backend or writes a file, in one
// function that `sandglass run` and `sandglass check` both call, so that what `check` calls valid is
// what `run` starts: the size limits (core/scene/run_limits.h) over every replica, each replica's fill,
// and the first stability check of every replica's grains as placed (a grain inside a wall is a scene
// error, not an instability at step 0).
#pragma once

#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/time_step.h"

namespace sg {

struct CheckedRun {
  std::vector<Scene> scenes;  // the replicas' scenes (the scene alone without [replicas])
  TimeStepReport time_step;
  double grains = 0;        // in all replicas
  double memory_bytes = 0;  // of the run on the CPU backend (run_memory_bytes), bytes
  double output_bytes = 0;  // the run's files (estimate_output_bytes), bytes
};

// Memory of a run of `scenes` (one per replica) on the CPU backend: per grain (run_limits.h) and per
// replica (its statistics grid of field sums, its time series and outputs' buffers), bytes.
double run_memory_bytes(const std::vector<Scene>& scenes);

// Bytes a run of `scenes` writes into its output folder: per replica its VTK snapshots (unless
// `snapshots` is false), timeseries.csv, particles_final.csv, summary.json and, with statistics, its
// fields.csv, arch.csv and centerline.csv; the checkpoint; for replicas replicas.csv. An estimate from
// the bytes each file takes per grain, row or cell (measured; docs/scenes.md, "Limits").
double estimate_output_bytes(const std::vector<Scene>& scenes, bool snapshots);

// Makes every check; throws SceneError listing every problem (file, key and what to change).
// `snapshots`: whether the run writes VTK snapshots (false for run --no-snapshots).
CheckedRun check_run(const Scene& scene, bool snapshots = true);

// The free space of the file system that holds `folder` (or its nearest existing parent), bytes; −1
// when it cannot be read or the file system has no blocks (/proc).
double free_disk_bytes(const std::string& folder);

}  // namespace sg
