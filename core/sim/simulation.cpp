#include "core/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/sim/recycler.h"

namespace sg {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
Scene with_step(Scene scene, double dt) {
  scene.dt = dt;
  return scene;
}
}  // namespace

Simulation::Simulation(const Scene& scene, const std::string& backend_kind, const BackendOptions& opt)
    : time_step_(compute_time_step(scene)),
      scene_(with_step(scene, time_step_.dt)),
      rng_(scene.seed ^ 0x9e3779b97f4a7c15ULL),
      health_(scene) {
  backend_ = make_backend(backend_kind, scene_, opt);
  initial_grains_ = static_cast<std::int64_t>(scene_.grains.size());
  if (scene_.hopper) {
    switches_.open_step = steps_for(scene_.hopper->settle_time);
    switches_.recycling = scene_.hopper->discharge == HopperSpec::Discharge::Recycle;
  }
  const double sample_dt = scene_.timeseries_every > 0 ? scene_.timeseries_every : scene_.end_time / 200.0;
  sample_every_ = std::max<std::uint64_t>(1, steps_for(sample_dt));
  snapshot_every_ = scene_.snapshot_every > 0 ? std::max<std::uint64_t>(1, steps_for(scene_.snapshot_every)) : 0;
  // Discharged grains are looked for every simulated millisecond: they fall a few mm in that time,
  // far less than the removal depth below the outlet.
  check_every_ = std::max<std::uint64_t>(1, steps_for(1e-3));
  if (scene_.hopper && scene_.statistics.enabled) {
    fields_ = std::make_unique<FieldAccumulator>(statistics_grid(scene_), scene_.gravity, scene_.statistics.epsilons);
    fields_every_ = std::max<std::uint64_t>(1, steps_for(scene_.statistics.sample_every));
  }
  if (health_.enabled()) health_every_ = std::max<std::uint64_t>(1, steps_for(scene_.stability.check_every));
  health_.check(*backend_, 0, 0.0);
  sample();
}

FieldGrid statistics_grid(const Scene& s) {
  const HopperSpec& h = *s.hopper;
  FieldGrid g;
  g.axisymmetric = h.shape == HopperSpec::Shape::Cylinder;
  g.cell = s.statistics.cell_size * h.sizes.largest();
  g.thickness = h.thickness;
  const double span = g.axisymmetric ? 0.5 * h.width : h.width;
  g.u0 = g.axisymmetric ? 0.0 : -0.5 * h.width;
  g.nu = std::max(1, static_cast<int>(std::ceil(span / g.cell - 1e-9)));
  g.z0 = -h.removal_depth;
  const double top = s.statistics.height > 0 ? s.statistics.height : std::min(h.height, 10.0 * h.outlet_width);
  g.nz = std::max(1, static_cast<int>(std::ceil((top - g.z0) / g.cell - 1e-9)));
  return g;
}

std::uint64_t Simulation::steps_for(double t) const { return static_cast<std::uint64_t>(std::llround(t / scene_.dt)); }

std::int64_t Simulation::grains_in_hopper(const ParticleView& v) const {
  if (!scene_.hopper) return static_cast<std::int64_t>(v.count);
  std::int64_t n = 0;
  for (std::size_t i = 0; i < v.count; ++i) n += v.z[i] > 0.0;
  return n;
}

void Simulation::sample() {
  // Grains in the hopper: centre above the bottom (z = 0) for hoppers, all grains otherwise.
  const StateTotals t = backend_->totals(scene_.hopper ? 0.0 : -std::numeric_limits<double>::infinity());
  TimeSeriesRow row;
  row.time = static_cast<double>(step_) * scene_.dt;
  row.grains_in_hopper = t.above;
  row.discharged_grains = discharged_grains_;
  row.discharged_mass = discharged_mass_;
  row.kinetic_translational = t.kinetic_translational;
  row.kinetic_rotational = t.kinetic_rotational;
  const std::size_t n = backend_->grain_count();
  row.mean_contacts = n ? t.contacts / static_cast<double>(n) : 0.0;
  series_.push_back(row);
}

void Simulation::sample_fields() {
  const Vec3d g = scene_.gravity;
  if (!backend_->sample_fields(fields_->grid().params(), g, fields_->epsilons())) fields_->add(backend_->host_view());
}

void Simulation::collect_fields() {
  std::vector<double> sums;
  double snapshots = 0;
  if (fields_ && backend_->take_field_sums(sums, snapshots)) fields_->add_sums(sums, snapshots);
}

void Simulation::handle_discharge() {
  if (!scene_.removal_below_z) return;
  const GrainSelection gone = backend_->grains_below(*scene_.removal_below_z);
  if (gone.size() == 0) return;
  for (double m : gone.mass) discharged_mass_ += m;
  discharged_grains_ += static_cast<std::int64_t>(gone.size());
  if (switches_.recycling) {
    const HopperSpec& h = *scene_.hopper;
    const TopLayer top = backend_->top_layer(recycling_obstacle_level(h));
    const std::vector<Vec3d> spots = place_at_top(top, gone.index, gone.radius, h, rng_);
    health_.on_relocation(gone, spots);
    backend_->relocate_grains(gone.index, spots);
  } else {
    std::vector<char> keep(backend_->grain_count(), 1);
    for (std::size_t i : gone.index) keep[i] = 0;
    backend_->remove_grains(keep);
  }
}

void Simulation::set_outlet_open(bool open) {
  if (scene_.outlet_wall < 0) throw std::logic_error("set_outlet_open: the scene has no outlet");
  switches_.open_step = UINT64_MAX;  // no automatic opening after a manual command
  backend_->set_slot_open(scene_.outlet_wall, open);
  health_.set_slot_open(scene_.outlet_wall, open);
  switches_.outlet_open = open;
  if (open && open_time_ < 0) open_time_ = static_cast<double>(step_) * scene_.dt;
}

void Simulation::set_recycling(bool recycle) {
  if (!scene_.hopper) throw std::logic_error("set_recycling: the scene has no hopper");
  switches_.recycling = recycle;
}

void Simulation::run_until(double t) {
  const std::uint64_t end = steps_for(t);
  while (step_ < end) {
    // Next step at which something is due.
    auto next_multiple = [this](std::uint64_t every) { return every ? (step_ / every + 1) * every : UINT64_MAX; };
    std::uint64_t next = std::min({end, next_multiple(sample_every_), next_multiple(snapshot_every_),
                                   next_multiple(check_every_), next_multiple(fields_every_),
                                   next_multiple(health_every_)});
    if (scene_.outlet_wall >= 0 && !switches_.outlet_open && switches_.open_step > step_)
      next = std::min(next, switches_.open_step);
    const std::uint64_t n = next - step_;
    const auto t0 = Clock::now();
    const std::size_t grains = backend_->grain_count();
    backend_->advance(n);
    step_seconds_ += seconds_since(t0);
    particle_steps_ += static_cast<double>(n) * static_cast<double>(grains);
    step_ = next;

    if (scene_.outlet_wall >= 0 && !switches_.outlet_open && step_ >= switches_.open_step) {
      backend_->set_slot_open(scene_.outlet_wall, true);
      health_.set_slot_open(scene_.outlet_wall, true);
      switches_.outlet_open = true;
      open_time_ = static_cast<double>(step_) * scene_.dt;
    }
    if (step_ % check_every_ == 0) handle_discharge();
    if (health_every_ && step_ % health_every_ == 0)
      health_.check(*backend_, step_, static_cast<double>(step_) * scene_.dt);
    if (step_ % sample_every_ == 0) sample();
    // Fields are averaged over the steady window only.
    if (fields_every_ && step_ % fields_every_ == 0 && switches_.outlet_open &&
        static_cast<double>(step_) * scene_.dt >= open_time_ + scene_.steady_after)
      sample_fields();
    if (snapshot_every_ && step_ % snapshot_every_ == 0 && snapshot_hook_)
      snapshot_hook_(static_cast<double>(step_) * scene_.dt, backend_->host_view());
  }
}

void Simulation::run(double end, const std::function<void(const Progress&)>& progress, double report_seconds) {
  const auto start = Clock::now();
  auto last = start;
  std::uint64_t last_step = step_;
  // Advance in slices of simulated time small enough to report about every report_seconds.
  double slice = std::max(scene_.dt, std::min(end / 100.0, 200.0 * scene_.dt));
  while (static_cast<double>(step_) * scene_.dt < end - 0.5 * scene_.dt) {
    const double target = std::min(end, static_cast<double>(step_) * scene_.dt + slice);
    run_until(target);
    const double since = seconds_since(last);
    if (since < 0.2 * report_seconds) slice *= 2.0;
    else if (since > 2.0 * report_seconds && slice > scene_.dt) slice *= 0.5;
    if (progress && (since >= report_seconds || static_cast<double>(step_) * scene_.dt >= end - 0.5 * scene_.dt)) {
      Progress p;
      p.time = static_cast<double>(step_) * scene_.dt;
      p.end_time = end;
      p.steps = step_;
      p.steps_per_second = static_cast<double>(step_ - last_step) / std::max(1e-9, since);
      p.grains_in_hopper = series_.empty() ? 0 : series_.back().grains_in_hopper;
      const double elapsed = seconds_since(start);
      p.eta_seconds = p.time > 0 ? elapsed * (end - p.time) / p.time : 0.0;
      progress(p);
      last = Clock::now();
      last_step = step_;
    }
  }
  finish();
}

void Simulation::finish() {
  collect_fields();
  // The last steps since the last check are checked too.
  if (health_every_ && step_ % health_every_ != 0)
    health_.check(*backend_, step_, static_cast<double>(step_) * scene_.dt);
  if (series_.empty() || series_.back().time < static_cast<double>(step_) * scene_.dt - 0.5 * scene_.dt) sample();
}

}  // namespace sg
