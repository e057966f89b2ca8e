#include "core/sim/run_checks.h"

#include <omp.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/backend/backend.h"
#include "core/scene/replicas.h"
#include "core/scene/run_limits.h"
#include "core/scene/toml_reader.h"
#include "core/sim/health_monitor.h"
#include "core/sim/simulation.h"
#include "core/stats/grain_sample.h"

namespace sg {

namespace {

// Bytes of the outputs, per grain, row, cell or file, measured on runs of the 60- and 300-grain test
// hoppers with replicas (CliCheck.CheckPrintsTheBytesARunWritesAndTheRunWritesAboutThat); the binary
// VTU arrays are exact: 3 + 1 + 3 + 3 doubles, 3 int32, the cell's int64 connectivity and offset and a
// uint8 type.
constexpr double kSnapshotBytesPerGrain = 109;
constexpr double kSnapshotBytesFixed = 3000;      // the XML head and the .pvd line
constexpr double kFinalCsvBytesPerGrain = 200;    // particles_final.csv
constexpr double kTimeseriesBytesPerRow = 60;     // timeseries.csv
constexpr double kFieldsBytesPerCell = 65;        // fields.csv (+ 10 per ε), arch.csv, centerline.csv
constexpr double kCheckpointBytesPerGrain = 700;  // checkpoint.sgc: state, springs, last good state
constexpr double kReplicaFixedBytes = 8000;       // summary.json, a replicas.csv row, the folder

// Memory of one replica beside its grains, bytes: measured as the growth of the peak resident memory of
// `sandglass run` of one-grain replicas between 256 and 1,024 (and 512 and 2,048) replicas, CPU backend:
// 34–98 kB each without statistics (its scene's copies, lane, neighbour grid, health monitor, outputs),
// and 39 bytes (about five doubles: the host's sums, the backend's, the averages and arches made of
// them) per field sum of its statistics grid (821 kB a replica of the default scene: 40 × 63 cells of
// 8 sums).
constexpr double kReplicaBytes = 100e3;
constexpr double kBytesPerFieldSum = 5 * sizeof(double);

double replica_memory_bytes(const Scene& s) {
  double bytes = kReplicaBytes;
  if (s.hopper && s.statistics.enabled) {
    const FieldGrid g = statistics_grid(s);
    const double sums = kFieldSumsFixed + static_cast<double>(s.statistics.epsilons.size());
    bytes += kBytesPerFieldSum * static_cast<double>(g.nu) * g.nz * sums;
  }
  return bytes;
}

double field_cells(const Scene& s) {
  if (!s.hopper || !s.statistics.enabled) return 0;
  const FieldGrid g = statistics_grid(s);
  return static_cast<double>(g.nu) * g.nz;
}

// The scene of replica r without its grains: what the estimates need, cheap to copy 65,536 times.
Scene replica_outline(const Scene& base, int r) {
  Scene s = base;
  const ReplicaSpec& rs = base.replicas;
  if (!rs.outlet_width.empty() && s.hopper) s.hopper->outlet_width = rs.outlet_width[r];
  if (!rs.grain_count.empty() && s.hopper) s.hopper->grain_count = rs.grain_count[r];
  return s;
}

double grains_of(const Scene& s) {
  return s.hopper ? static_cast<double>(s.hopper->grain_count) : static_cast<double>(s.grains.size());
}

std::string replica_name(const Scene& scene, int r) {
  return "replica " + std::to_string(r) + " (seed " + std::to_string(replica_seed(scene, r)) + ")";
}

}  // namespace

double run_memory_bytes(const std::vector<Scene>& scenes) {
  double bytes = 0;
  for (const Scene& s : scenes) bytes += run_memory_bytes(grains_of(s), s.walls.size()) + replica_memory_bytes(s);
  return bytes;
}

double estimate_output_bytes(const std::vector<Scene>& scenes, bool snapshots) {
  double bytes = 0, grains = 0;
  for (const Scene& s : scenes) {
    const double n = grains_of(s);
    grains += n;
    const double rows = s.timeseries_every > 0 ? std::floor(s.end_time / s.timeseries_every) + 1 : 201;
    bytes += kReplicaFixedBytes + rows * kTimeseriesBytesPerRow + n * kFinalCsvBytesPerGrain;
    if (snapshots && s.snapshot_every > 0)
      bytes += (std::floor(s.end_time / s.snapshot_every) + 1) * (kSnapshotBytesFixed + n * kSnapshotBytesPerGrain);
    const double eps = static_cast<double>(s.statistics.epsilons.size());
    bytes += field_cells(s) * (kFieldsBytesPerCell + 10 * eps);
  }
  return bytes + grains * kCheckpointBytesPerGrain;
}

double free_disk_bytes(const std::string& folder) {
  std::filesystem::path p = folder.empty() ? "." : folder;
  std::error_code ec;
  while (!p.empty() && !std::filesystem::exists(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  struct statvfs fs {};
  // A file system of no blocks (/proc, /sys) has no size to judge: the folder lock refuses it.
  if (statvfs(p.c_str(), &fs) != 0 || fs.f_blocks == 0) return -1;
  return static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
}

CheckedRun check_run(const Scene& scene, bool snapshots) {
  CheckedRun out;
  out.time_step = compute_time_step(scene);
  // The sizes first, from the replicas' outlines: nothing is filled or allocated for a run refused.
  std::vector<Scene> outlines;
  if (scene.replicas.count == 0) outlines.push_back(scene);
  else {
    Scene bare = scene;
    bare.grains.clear();
    outlines.reserve(scene.replicas.count);
    for (int r = 0; r < scene.replicas.count; ++r) outlines.push_back(replica_outline(bare, r));
  }
  for (const Scene& s : outlines) out.grains += grains_of(s);
  out.memory_bytes = run_memory_bytes(outlines);
  out.output_bytes = estimate_output_bytes(outlines, snapshots);
  outlines.clear();
  std::vector<std::string> problems = run_size_problems(scene, out.time_step, out.grains, out.memory_bytes);
  if (!problems.empty()) throw SceneError(problems);

  out.scenes = replica_scenes(scene);  // throws SceneError naming each replica whose fill does not fit
  if (!scene.stability.enabled) return out;
  // The run's first stability check, made here on the CPU: a grain placed inside a wall (or
  // overlapping another) is a scene error.
  BackendOptions opt;
  opt.threads = std::max(1, omp_get_max_threads());
  std::vector<Scene> stepped = out.scenes;
  std::vector<HealthLimits> limits;
  for (Scene& s : stepped) s.dt = out.time_step.dt, limits.push_back(health_limits(s));
  const std::unique_ptr<Backend> backend = make_backend("cpu", stepped, opt);
  const std::vector<HealthReport> first = backend->check_replica_health(limits, std::vector<char>(stepped.size(), 1));
  int failed = 0;
  for (std::size_t r = 0; r < first.size(); ++r) {
    if (first[r].ok()) continue;
    if (++failed > 10) continue;
    const std::string who = scene.replicas.count > 0 ? replica_name(scene, static_cast<int>(r)) + ": " : "";
    problems.push_back(scene.source_path + ": " + who + "the grains as placed fail the run's first stability check: " +
                       describe(first[r]) + "; move them (or the walls) apart");
  }
  if (failed > 10) problems.push_back(scene.source_path + ": and " + std::to_string(failed - 10) + " more replicas");
  if (!problems.empty()) throw SceneError(problems);
  return out;
}

}  // namespace sg
