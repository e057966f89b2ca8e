#include "core/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/sim/recycler.h"

namespace sg {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The replicas' scenes with dt resolved; they must agree on everything the run's clock and events
// share (each may differ in its grains, walls and seed).
std::vector<Scene> resolved(const std::vector<Scene>& replicas, const TimeStepReport& ts) {
  if (replicas.empty()) throw std::invalid_argument("Simulation: no scene");
  std::vector<Scene> out = replicas;
  const Scene& a = out[0];
  for (std::size_t r = 0; r < out.size(); ++r) {
    Scene& s = out[r];
    const double dt = compute_time_step(s).dt;
    const bool hopper_same = !a.hopper == !s.hopper && (!a.hopper || (a.hopper->settle_time == s.hopper->settle_time &&
                                                                      a.hopper->discharge == s.hopper->discharge));
    const bool same = dt == ts.dt && s.end_time == a.end_time && s.timeseries_every == a.timeseries_every &&
                      s.snapshot_every == a.snapshot_every && s.steady_after == a.steady_after &&
                      s.statistics.enabled == a.statistics.enabled &&
                      s.statistics.sample_every == a.statistics.sample_every &&
                      s.stability.enabled == a.stability.enabled &&
                      s.stability.check_every == a.stability.check_every && s.outlet_wall == a.outlet_wall &&
                      hopper_same;
    if (!same)
      throw std::invalid_argument("Simulation: replica " + std::to_string(r) +
                                  " differs from replica 0 in its time step, end time, outlet opening, discharge or "
                                  "output cadences; replicas may differ only in their grains, walls and seed");
    s.dt = ts.dt;
  }
  return out;
}
}  // namespace

Simulation::Lane::Lane(const Scene& s)
    : scene(s),
      rng(s.seed ^ 0x9e3779b97f4a7c15ULL),
      initial_grains(static_cast<std::int64_t>(s.grains.size())),
      health(s) {}

Simulation::Simulation(const Scene& scene, const std::string& backend_kind, const BackendOptions& opt)
    : Simulation(std::vector<Scene>{scene}, backend_kind, opt) {}

Simulation::Simulation(const std::vector<Scene>& replicas, const std::string& backend_kind, const BackendOptions& opt)
    : time_step_(compute_time_step(replicas.at(0))) {
  std::vector<Scene> scenes = resolved(replicas, time_step_);
  lanes_.reserve(scenes.size());
  for (const Scene& s : scenes) lanes_.emplace_back(s);
  backend_ = make_backend(backend_kind, scenes, opt);
  if (opt.tune_threads && opt.threads > 1 && backend_->set_threads(opt.threads))
    tuner_ = std::make_unique<ThreadTuner>(opt.threads);
  const Scene& b = base();
  if (b.hopper) {
    switches_.open_step = steps_for(b.hopper->settle_time);
    switches_.recycling = b.hopper->discharge == HopperSpec::Discharge::Recycle;
  }
  const double sample_dt = b.timeseries_every > 0 ? b.timeseries_every : b.end_time / 200.0;
  sample_every_ = std::max<std::uint64_t>(1, steps_for(sample_dt));
  snapshot_every_ = b.snapshot_every > 0 ? std::max<std::uint64_t>(1, steps_for(b.snapshot_every)) : 0;
  // Discharged grains are looked for every simulated millisecond: they fall a few mm in that time,
  // far less than the removal depth below the outlet.
  check_every_ = std::max<std::uint64_t>(1, steps_for(1e-3));
  if (b.hopper && b.statistics.enabled) {
    for (Lane& l : lanes_)
      l.fields = std::make_unique<FieldAccumulator>(statistics_grid(l.scene), l.scene.gravity,
                                                    l.scene.statistics.epsilons);
    fields_every_ = std::max<std::uint64_t>(1, steps_for(b.statistics.sample_every));
  }
  if (lanes_[0].health.enabled()) health_every_ = std::max<std::uint64_t>(1, steps_for(b.stability.check_every));
  check_health();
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

std::uint64_t Simulation::steps_for(double t) const { return static_cast<std::uint64_t>(std::llround(t / base().dt)); }

std::int64_t Simulation::grains_in_hopper(const ParticleView& v) const {
  if (!base().hopper) return static_cast<std::int64_t>(v.count);
  std::int64_t n = 0;
  for (std::size_t i = 0; i < v.count; ++i) n += v.z[i] > 0.0;
  return n;
}

ParticleView Simulation::replica_slice(const ParticleView& all, int r) const {
  const std::size_t first = backend_->replica_first(r);
  return slice_of(all, first, backend_->replica_first(r + 1) - first);
}

ParticleView Simulation::replica_view(int r) {
  if (const ReplicaFailure* f = failure(r)) return make_host_view(f->last_good);
  return replica_slice(backend_->host_view(), r);
}

bool Simulation::all_stopped() const {
  for (const Lane& l : lanes_)
    if (!l.failure) return false;
  return true;
}

void Simulation::sample() {
  // Grains in the hopper: centre above the bottom (z = 0) for hoppers, all grains otherwise.
  const double level = base().hopper ? 0.0 : -std::numeric_limits<double>::infinity();
  const std::vector<StateTotals> totals = backend_->replica_totals(std::vector<double>(lanes_.size(), level));
  auto finite = [](const StateTotals& t) {
    return std::isfinite(t.kinetic_translational) && std::isfinite(t.kinetic_rotational);
  };
  // A blow-up since the last stability check: check now, so that it stops the run (or its replica)
  // with the last good state, as the next check would have (the time series never holds the bad row).
  if (lanes_[0].health.enabled() && !std::all_of(totals.begin(), totals.end(), finite)) check_health();
  for (std::size_t r = 0; r < lanes_.size(); ++r) {
    Lane& l = lanes_[r];
    if (l.failure) continue;
    const StateTotals& t = totals[r];
    if (!finite(t)) {
      // With the checks on, the check above has stopped this replica; with them off, this is the only
      // sign, and the results from here on would be meaningless.
      const std::string who = lanes_.size() > 1
                                  ? "replica " + std::to_string(r) + " (seed " + std::to_string(l.scene.seed) + ")"
                                  : "the run";
      throw BlownUpError(who + " blew up by t = " + std::to_string(static_cast<double>(step_) * base().dt) +
                         " s: its kinetic energy is not finite (a grain's speed or position overflowed). The "
                         "stability checks are off ([stability] enabled = false), so no last good state was "
                         "kept: turn them on to stop at the first bad step, or take a smaller time step");
    }
    TimeSeriesRow row;
    row.time = static_cast<double>(step_) * base().dt;
    row.grains_in_hopper = t.above;
    row.discharged_grains = l.discharged_grains;
    row.discharged_mass = l.discharged_mass;
    row.kinetic_translational = t.kinetic_translational;
    row.kinetic_rotational = t.kinetic_rotational;
    const std::size_t n = backend_->replica_first(static_cast<int>(r) + 1) -
                          backend_->replica_first(static_cast<int>(r));
    row.mean_contacts = n ? t.contacts / static_cast<double>(n) : 0.0;
    l.series.push_back(row);
  }
}

void Simulation::sample_fields() {
  // On the backend's side when it can (CUDA: each replica on its own grid, nothing copied to the host).
  std::vector<FieldGridParams> grids;
  bool same_eps = true;
  for (const Lane& l : lanes_) {
    grids.push_back(l.fields->grid().params());
    same_eps = same_eps && l.fields->epsilons() == lanes_[0].fields->epsilons();
  }
  if (same_eps && backend_->sample_fields(grids, base().gravity, lanes_[0].fields->epsilons())) return;
  if (lanes_.size() == 1) {
    lanes_[0].fields->add(backend_->host_view());
    return;
  }
  const ParticleView all = backend_->host_view();
  for (int r = 0; r < replica_count(); ++r)
    if (!lanes_[r].failure) lanes_[r].fields->add(replica_slice(all, r));
}

void Simulation::collect_fields() {
  std::vector<double> sums;
  double snapshots = 0;
  if (!lanes_[0].fields || !backend_->take_field_sums(sums, snapshots)) return;
  // Replica after replica; a stopped replica's share (its sums up to its stop were collected then) is
  // dropped.
  std::size_t at = 0;
  for (Lane& l : lanes_) {
    const std::size_t n = l.fields->sums().size();
    if (at + n > sums.size()) throw std::logic_error("collect_fields: the backend's field sums are too short");
    if (!l.failure) l.fields->add_sums(std::vector<double>(sums.begin() + at, sums.begin() + at + n), snapshots);
    at += n;
  }
}

void Simulation::set_recycling(bool recycle) {
  if (!base().hopper) throw std::logic_error("set_recycling: the scene has no hopper");
  switches_.recycling = recycle;
}

void Simulation::open_outlet_by_itself() {
  backend_->set_slot_open(base().outlet_wall, true);
  for (Lane& l : lanes_) l.health.set_slot_open(base().outlet_wall, true);
  switches_.outlet_open = true;
  open_time_ = static_cast<double>(step_) * base().dt;
}

void Simulation::run_until(double t) {
  const std::uint64_t end = steps_for(t);
  while (step_ < end && !all_stopped() && !stop_requested()) {
    // Next step at which something is due.
    auto next_multiple = [this](std::uint64_t every) { return every ? (step_ / every + 1) * every : UINT64_MAX; };
    std::uint64_t next = std::min({end, next_multiple(sample_every_), next_multiple(snapshot_every_),
                                   next_multiple(check_every_), next_multiple(fields_every_),
                                   next_multiple(health_every_)});
    if (base().outlet_wall >= 0 && !switches_.outlet_open && switches_.open_step > step_)
      next = std::min(next, switches_.open_step);
    const std::uint64_t n = next - step_;
    const auto t0 = Clock::now();
    const std::size_t grains = backend_->grain_count();
    backend_->advance(n);
    step_seconds_ += seconds_since(t0);
    particle_steps_ += static_cast<double>(n) * static_cast<double>(grains);
    step_ = next;
    const double now = static_cast<double>(step_) * base().dt;

    if (base().outlet_wall >= 0 && !switches_.outlet_open && step_ >= switches_.open_step) open_outlet_by_itself();
    auto t1 = Clock::now();
    if (step_ % check_every_ == 0) handle_discharge(), discharge_seconds_ += seconds_since(t1);
    if (health_every_ && step_ % health_every_ == 0) check_health();
    t1 = Clock::now();
    if (step_ % sample_every_ == 0) sample();
    // Fields are averaged over the steady window only.
    if (fields_every_ && step_ % fields_every_ == 0 && switches_.outlet_open && now >= open_time_ + base().steady_after)
      sample_fields();
    sample_seconds_ += seconds_since(t1);
    if (snapshot_every_ && step_ % snapshot_every_ == 0 && !snapshot_hooks_.empty()) {
      const ParticleView all = backend_->host_view();
      for (const SnapshotHook& hook : snapshot_hooks_) hook(now, all);
    }
  }
}

void Simulation::run(double end, const std::function<void(const Progress&)>& progress, double report_seconds,
                     const std::function<double()>& at_slice_end) {
  const auto start = Clock::now();
  auto last = start;
  std::uint64_t last_step = step_;
  const double dt = base().dt;
  // Advance in slices of simulated time small enough to report about every report_seconds. A thread
  // tuner starts on the shortest slice it judges, so that its first probe comes early.
  double slice = std::max(dt, std::min(end / 100.0, 200.0 * dt));
  if (tuner_) slice = std::min(slice, static_cast<double>(ThreadTuner::kShortSliceSteps) * dt);
  double pause = at_slice_end ? at_slice_end() : end;  // where the caller wants a slice to end, s
  while (static_cast<double>(step_) * dt < end - 0.5 * dt && !all_stopped()) {
    if (stop_requested()) return;
    const bool probe = tuner_ && tuner_->probing();
    const double length = probe ? std::min(slice, ThreadTuner::kShortSliceSteps * dt) : slice;
    double target = std::min(end, static_cast<double>(step_) * dt + std::max(dt, length));
    if (pause > static_cast<double>(step_) * dt + 0.5 * dt) target = std::min(target, pause);
    const std::uint64_t slice_first = step_;
    const auto slice_start = Clock::now();
    run_until(target);
    if (at_slice_end) pause = at_slice_end();
    if (tuner_) backend_->set_threads(tuner_->after_slice(step_ - slice_first, seconds_since(slice_start)));
    const double since = seconds_since(last);
    if (!probe && since < 0.2 * report_seconds) slice *= 2.0;  // a probe's short slice says nothing of it
    else if (!probe && since > 2.0 * report_seconds && slice > dt) slice *= 0.5;
    if (progress && (since >= report_seconds || static_cast<double>(step_) * dt >= end - 0.5 * dt)) {
      Progress p;
      p.time = static_cast<double>(step_) * dt;
      p.end_time = end;
      p.steps = step_;
      p.steps_per_second = static_cast<double>(step_ - last_step) / std::max(1e-9, since);
      for (const Lane& l : lanes_)
        if (!l.failure && !l.series.empty()) p.grains_in_hopper += l.series.back().grains_in_hopper;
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
  if (health_every_ && step_ % health_every_ != 0) check_health();
  const double now = static_cast<double>(step_) * base().dt;
  bool due = false;
  for (const Lane& l : lanes_)
    due = due || (!l.failure && (l.series.empty() || l.series.back().time < now - 0.5 * base().dt));
  if (due) sample();
}

}  // namespace sg
