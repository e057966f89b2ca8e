#include "core/sim/run_output.h"

#include <cstdio>

#include "core/io/atomic_file.h"
#include "core/io/byte_stream.h"
#include "core/io/output_writes.h"
#include "core/io/particles_csv.h"
#include "core/sim/instability_output.h"
#include "core/sim/snapshot_scene.h"
#include "core/state/drawn_free_fall.h"
#include "core/stats/arch.h"

#include <cmath>

namespace sg {

std::string timeseries_csv(const std::vector<TimeSeriesRow>& rows) {
  std::string out = "time_s,grains_in_hopper,discharged_grains,discharged_mass_kg,kinetic_energy_translational_J,"
                    "kinetic_energy_rotational_J,mean_contacts\n";
  char line[256];
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "%.9g,%lld,%lld,%.9g,%.9g,%.9g,%.6g\n", r.time,
                  static_cast<long long>(r.grains_in_hopper), static_cast<long long>(r.discharged_grains),
                  r.discharged_mass, r.kinetic_translational, r.kinetic_rotational, r.mean_contacts);
    out += line;
  }
  return out;
}

RunOutput::RunOutput(const std::string& dir, Simulation& sim, bool snapshots, int replica, bool resuming,
                     std::optional<std::pair<double, double>> frame_speed_range)
    : dir_(dir), sim_(sim), replica_(replica), frame_speed_range_(frame_speed_range) {
  ensure_directory(dir_);
  if (!snapshots || sim.scene(replica).snapshot_every <= 0) return;
  ensure_directory(dir_ + "/snapshots");
  snapshots_ = true;
  sim.add_snapshot_hook([this](double t, const ParticleView& all) {
    if (!sim_.failure(replica_)) write_snapshot(t, sim_.replica_slice(all, replica_));
  });
  if (!resuming) write_snapshot(static_cast<double>(sim.steps()) * sim.scene().dt, sim.replica_view(replica));
}

void RunOutput::save_state(ByteWriter& out) const {
  out.put(snapshots_), out.put(snapshot_index_), out.put(last_snapshot_time_);
  out.put<std::uint64_t>(pvd_.size());
  for (std::size_t i = 0; i < pvd_.size(); ++i) out.put(pvd_.time(i)), out.put(pvd_.file(i));
}

void RunOutput::restore_state(ByteReader& in) {
  bool snapshots = false;
  in.get(snapshots);
  if (snapshots != snapshots_) in.fail("the saved run wrote snapshots where this one does not, or the other way");
  in.get(snapshot_index_), in.get(last_snapshot_time_);
  std::uint64_t n = 0;
  in.get(n);
  // The list must be the one this writer makes up to the restored step: snapshot_NNNNNN.vtu in order,
  // at times in order, none after the step (an edited list would name other files in snapshots.pvd).
  if (snapshot_index_ < 0 || n != static_cast<std::uint64_t>(snapshot_index_))
    in.fail("holds " + std::to_string(n) + " snapshots where its count says " + std::to_string(snapshot_index_));
  const double dt = sim_.scene().dt, now = static_cast<double>(sim_.steps()) * dt;
  pvd_ = PvdCollection();
  double last = -1;
  for (std::uint64_t i = 0; i < n; ++i) {
    double time = 0;
    std::string file;
    in.get(time), in.get(file);
    if (file != snapshot_file_name(static_cast<int>(i)) || !(time >= last) || time > now + 0.5 * dt)
      in.fail("snapshot " + std::to_string(i) + " is not the one this run writes up to its t = " + std::to_string(now) +
              " s");
    pvd_.add(time, file);
    last = time;
  }
  if (last_snapshot_time_ != last) in.fail("the time of the last snapshot is not that of the list's last");
}

std::string RunOutput::snapshot_file_name(int index) {
  char name[64];
  std::snprintf(name, sizeof name, "snapshots/snapshot_%06d.vtu", index);
  return name;
}

void RunOutput::write_snapshot(double time, const ParticleView& v) {
  const std::string name = snapshot_file_name(snapshot_index_++);
  // What a picture of it needs: the grains drawn as free-falling, and the scene as it stands now.
  const Scene& scene = sim_.scene(replica_);
  SnapshotExtras extras;
  extras.free_fall = drawn_free_fall_flags(v, {scene.gravity.x, scene.gravity.y, scene.gravity.z},
                                           scene.statistics.epsilon);
  add_snapshot_scene(snapshot_scene(scene, sim_.outlet_open(), frame_speed_range_), extras);
  write_vtu(dir_ + "/" + name, v, time, extras);
  pvd_.add(time, name);
  last_snapshot_time_ = time;
  pvd_.write(dir_ + "/snapshots.pvd");
  write_timeseries();
}

void RunOutput::write_timeseries() const {
  write_file_atomically(dir_ + "/timeseries.csv", timeseries_csv(sim_.timeseries(replica_)));
}

void RunOutput::write_final(const RunSummary& summary) {
  const double now = static_cast<double>(sim_.steps()) * sim_.scene().dt;
  const bool stopped = sim_.failure(replica_) != nullptr;
  // Each file on its own: one that cannot be written must not cost the others (OutputError at the end).
  OutputWrites writes;
  if (snapshots_ && !stopped && now > last_snapshot_time_ + 0.5 * sim_.scene().dt)
    writes.attempt(dir_ + "/snapshots", [&] { write_snapshot(now, sim_.replica_view(replica_)); });
  writes.attempt(dir_ + "/timeseries.csv", [&] { write_timeseries(); });
  if (stopped) writes.attempt(dir_ + "/instability.json", [&] { write_replica_instability(dir_, sim_, replica_); });
  else
    writes.attempt(dir_ + "/particles_final.csv",
                   [&] { write_particles_csv(dir_ + "/particles_final.csv", sim_.replica_view(replica_)); });
  const FieldAccumulator* fields = sim_.fields(replica_);
  if (fields && fields->snapshots() > 0) {
    const Scene& sc = sim_.scene(replica_);
    writes.attempt(dir_ + "/fields.csv",
                   [&] { write_statistics_files(dir_, *fields, sc.statistics, sc.hopper->outlet_width); });
  }
  // summary.json last, naming what is missing: a run whose files are not all there is not "completed".
  RunSummary said = summary;
  said.outputs_not_written = writes.failures();
  writes.attempt(dir_ + "/summary.json", [&] { write_file_atomically(dir_ + "/summary.json", summary_json(said)); });
  writes.finish();
}

void write_statistics_files(const std::string& dir, const FieldAccumulator& fields, const StatisticsSpec& spec,
                            double outlet_width) {
  const double half = 0.5 * outlet_width;
  OutputWrites writes;
  writes.attempt(dir + "/fields.csv", [&] { write_file_atomically(dir + "/fields.csv", fields_csv(fields)); });
  const double g = std::sqrt(glm::dot(fields.gravity(), fields.gravity()));
  const auto arches = find_arches(fields, spec, half, g);
  // arch.csv also holds the free-fall arch for each sampled ε, after the three definitions.
  std::vector<ArchResult> all = arches;
  for (ArchResult& a : free_fall_arches_by_epsilon(fields, spec, half)) all.push_back(std::move(a));
  writes.attempt(dir + "/arch.csv", [&] { write_file_atomically(dir + "/arch.csv", arch_csv(all, half)); });
  writes.attempt(dir + "/centerline.csv", [&] {
    write_file_atomically(dir + "/centerline.csv", centerline_csv(fields, spec, arches[0].height, g));
  });
  writes.finish();
}

}  // namespace sg
