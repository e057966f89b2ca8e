// Simulation's checkpoints: the driver's own state around the backend's (core/sim/checkpoint.h writes
// them into a file). The cadences (sample, snapshot, check steps) are not saved: the scene gives them.
#include <sstream>
#include <stdexcept>

#include "core/io/byte_stream.h"
#include "core/sim/simulation.h"

namespace sg {

namespace {
constexpr std::uint32_t kSimulationStateTag = 0x53494d31;  // "SIM1": the layout below

std::string rng_text(const std::mt19937_64& rng) {
  std::ostringstream s;
  s << rng;
  return s.str();
}
}  // namespace

void Simulation::save_state(ByteWriter& out) {
  out.put(kSimulationStateTag);
  out.put(step_), out.put<std::uint64_t>(lanes_.size());
  backend_->save_state(out);
  out.put(open_time_), out.put(switches_.recycling), out.put(switches_.outlet_open), out.put(switches_.open_step),
      out.put(particle_steps_), out.put(step_seconds_), out.put(health_seconds_);
  out.put(stop_alone_), out.put(checkpoint_first_);
  for (const Lane& l : lanes_) {
    out.put(rng_text(l.rng));
    out.put(l.initial_grains), out.put(l.discharged_grains), out.put(l.discharged_mass);
    out.put(l.series);
    out.put(l.fields != nullptr);
    if (l.fields) out.put(l.fields->sums()), out.put(l.fields->snapshot_weight());
    l.health.save(out);
    out.put(l.failure != nullptr);
    if (!l.failure) continue;
    out.put(l.failure->report), out.put(l.failure->last_good_step), out.put(l.failure->last_good_time);
    put_state(out, l.failure->last_good);
  }
}

namespace {
// The head both restore_state() and continue_from() read: the step and the replica count.
std::uint64_t read_head(ByteReader& in, std::size_t lanes) {
  std::uint32_t tag = 0;
  in.get(tag);
  if (tag != kSimulationStateTag) in.fail("not the state of a run");
  std::uint64_t step = 0, replicas = 0;
  in.get(step), in.get(replicas);
  in.expect(replicas, lanes, "replicas");
  return step;
}
}  // namespace

namespace {
// A replica's restored records against the step they are of (a checkpoint edited and its hash
// recomputed must not resume): rows in time order, none after the step, counts that can be.
void check_records(ByteReader& in, const std::vector<TimeSeriesRow>& series, double now, double dt,
                   std::int64_t initial, std::int64_t discharged, std::size_t grains_now, bool recycling_scene) {
  double last = -0.5 * dt;
  for (const TimeSeriesRow& row : series) {
    if (!(row.time >= last) || row.time > now + 0.5 * dt)
      in.fail("a time-series row at t = " + std::to_string(row.time) +
              " s is out of order or after the state's t = " + std::to_string(now) + " s");
    last = row.time;
  }
  if (discharged < 0 || (!recycling_scene && discharged > initial))
    in.fail("holds " + std::to_string(discharged) + " discharged grains of " + std::to_string(initial));
  if (grains_now > static_cast<std::size_t>(initial))
    in.fail("holds " + std::to_string(grains_now) + " grains in a replica that started with " +
            std::to_string(initial));
}
}  // namespace

void Simulation::restore_state(ByteReader& in) {
  std::vector<std::int64_t> initial;
  for (const Lane& l : lanes_) initial.push_back(l.initial_grains);
  step_ = read_head(in, lanes_.size());
  backend_->restore_state(in, false);
  in.get(open_time_), in.get(switches_.recycling), in.get(switches_.outlet_open), in.get(switches_.open_step),
      in.get(particle_steps_), in.get(step_seconds_), in.get(health_seconds_);
  in.get(stop_alone_), in.get(checkpoint_first_);
  for (Lane& l : lanes_) {
    std::string rng;
    in.get(rng);
    std::istringstream rs(rng);
    rs >> l.rng;
    if (!rs) in.fail("a replica's random-number state cannot be read");
    in.get(l.initial_grains), in.get(l.discharged_grains), in.get(l.discharged_mass);
    in.get(l.series);
    const std::size_t r = static_cast<std::size_t>(&l - lanes_.data());
    in.expect(static_cast<std::uint64_t>(l.initial_grains), static_cast<std::uint64_t>(initial[r]),
              "grains at the start of a replica");
    check_records(in, l.series, static_cast<double>(step_) * base().dt, base().dt, l.initial_grains,
                  l.discharged_grains, backend_->replica_first(r + 1) - backend_->replica_first(r),
                  l.scene.hopper &&
                      (switches_.recycling || l.scene.hopper->discharge == HopperSpec::Discharge::Recycle));
    bool fields = false;
    in.get(fields);
    if (fields != (l.fields != nullptr)) in.fail("the saved run's statistics do not match the scene's");
    if (fields) {
      std::vector<double> sums;
      double snapshots = 0;
      in.get(sums), in.get(snapshots);
      in.expect(sums.size(), l.fields->sums().size(), "field sums");
      l.fields->restore(std::move(sums), snapshots);
    }
    l.health.restore(in);
    bool failed = false;
    in.get(failed);
    l.failure.reset();
    if (!failed) continue;
    l.failure = std::make_unique<ReplicaFailure>();
    in.get(l.failure->report), in.get(l.failure->last_good_step), in.get(l.failure->last_good_time);
    get_state(in, l.failure->last_good);
    if (l.failure->last_good_step > step_) in.fail("a replica's last good state is after the state's step");
  }
}

void Simulation::continue_from(ByteReader& in) {
  step_ = read_head(in, lanes_.size());
  backend_->restore_state(in, true);
  open_time_ = -1, particle_steps_ = 0, step_seconds_ = 0, health_seconds_ = 0;
  checkpoint_first_.clear();
  for (int r = 0; r < replica_count(); ++r) {
    Lane& l = lanes_[r];
    l.initial_grains = static_cast<std::int64_t>(backend_->replica_first(r + 1) - backend_->replica_first(r));
    l.discharged_grains = 0, l.discharged_mass = 0;
    l.series.clear();
    l.health = HealthMonitor(l.scene);
    l.failure.reset();
  }
  // The outlet opens now if this run's settle time has passed (the saved fill's gate is shut).
  if (base().outlet_wall >= 0 && switches_.open_step != UINT64_MAX && step_ >= switches_.open_step)
    open_outlet_by_itself();
  check_health();
  sample();
}

}  // namespace sg
