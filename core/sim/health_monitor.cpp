#include "core/sim/health_monitor.h"

#include "core/io/byte_stream.h"

#include <algorithm>
#include <limits>
#include <chrono>
#include <cmath>

#include "core/physics/sphere.h"

namespace sg {

namespace {

double largest_diameter(const Scene& s) {
  double d = s.hopper ? s.hopper->sizes.largest() : 0.0;
  for (const auto& g : s.grains) d = std::max(d, 2.0 * g.radius);
  return d;
}

double smallest_radius(const Scene& s) {
  double r = s.hopper ? 0.5 * s.hopper->sizes.smallest() : std::numeric_limits<double>::infinity();
  for (const auto& g : s.grains) r = std::min(r, g.radius);
  return r;
}

}  // namespace

HealthLimits health_limits(const Scene& s) {
  HealthLimits lim;
  const StabilitySpec& st = s.stability;
  lim.walls = s.walls;
  lim.gravity = s.gravity;
  lim.max_overlap_fraction = st.max_overlap;
  const double g = std::sqrt(glm::dot(s.gravity, s.gravity));
  const double margin = st.domain_margin * largest_diameter(s);
  Vec3d lo, hi;
  double fastest = 0;  // m/s
  if (s.hopper) {
    // The walls bound x and y; grains live between the removal plane and the top of the walls.
    const HopperSpec& h = *s.hopper;
    const bool silo = h.shape == HopperSpec::Shape::Cylinder;
    lo = Vec3d{-0.5 * h.width, silo ? -0.5 * h.width : 0.0, -h.removal_depth};
    hi = Vec3d{0.5 * h.width, silo ? 0.5 * h.width : h.thickness, h.height};
    const Vec3d span = hi - lo + Vec3d{2 * margin, 2 * margin, 2 * margin};
    // Grains start and are recycled at rest: the fastest is a fall through the whole box.
    fastest = std::sqrt(2.0 * std::abs(glm::dot(s.gravity, span)));
  } else {
    // Explicit grains: no grain at most `fastest` for end_time leaves their box grown by that reach.
    lo = hi = s.grains.empty() ? Vec3d{0, 0, 0} : s.grains[0].position;
    double v0 = 0;
    for (const auto& gr : s.grains) {
      lo = glm::min(lo, gr.position), hi = glm::max(hi, gr.position);
      const double spin = std::sqrt(glm::dot(gr.angular_velocity, gr.angular_velocity)) * gr.radius;
      v0 = std::max(v0, std::sqrt(glm::dot(gr.velocity, gr.velocity)) + spin);
    }
    fastest = v0 + g * s.end_time;
    const double reach = st.speed_factor * fastest * s.end_time;
    lo -= Vec3d{reach, reach, reach}, hi += Vec3d{reach, reach, reach};
  }
  lim.domain_lo = lo - Vec3d{margin, margin, margin};
  lim.domain_hi = hi + Vec3d{margin, margin, margin};
  // A scene at rest without gravity has no speed to compare with: then one diameter per millisecond.
  lim.max_speed = st.speed_factor * (fastest > 0 ? fastest : largest_diameter(s) / 1e-3);
  // Faster than half the smallest radius per step, a grain can step over a contact (tunnel).
  if (s.dt > 0) lim.max_speed = std::min(lim.max_speed, 0.5 * smallest_radius(s) / s.dt);
  return lim;
}

InstabilityError::InstabilityError(const HealthReport& report, std::uint64_t last_good_step, double last_good_time)
    : std::runtime_error(describe(report)),
      report_(report),
      last_good_step_(last_good_step),
      last_good_time_(last_good_time) {}

HealthMonitor::HealthMonitor(const Scene& s)
    : enabled_(s.stability.enabled),
      limits_(health_limits(s)),
      tolerance_(s.stability.energy_tolerance),
      diameter_(largest_diameter(s)),
      margin_(s.stability.domain_margin * diameter_),
      speed_factor_(s.stability.speed_factor) {
  // The corner of the box lowest along g maximises g·x over the box.
  const Vec3d& g = limits_.gravity;
  for (int k = 0; k < 3; ++k)
    lowest_potential_per_kg_ += g[k] * (g[k] > 0 ? limits_.domain_hi[k] : limits_.domain_lo[k]);
}

void HealthMonitor::on_relocation(const GrainSelection& movers, const std::vector<Vec3d>& spots) {
  const Vec3d& g = limits_.gravity;
  for (std::size_t k = 0; k < movers.size(); ++k) {
    const double m = movers.mass[k], r = movers.radius[k];
    const Vec3d lift = spots[k] - movers.centre[k];
    const double v2 = glm::dot(movers.velocity[k], movers.velocity[k]);
    const double w2 = glm::dot(movers.spin[k], movers.spin[k]);
    budget_ += -m * glm::dot(g, lift) - translational_kinetic_energy(m, v2) - rotational_kinetic_energy(m, r, w2);
    // The recycler may stack grains above the walls' top when its band is crowded: the domain, and
    // the fall through it, grow to include every spot it chose.
    limits_.domain_lo = glm::min(limits_.domain_lo, spots[k] - Vec3d{margin_, margin_, margin_});
    limits_.domain_hi = glm::max(limits_.domain_hi, spots[k] + Vec3d{margin_, margin_, margin_});
  }
  const double fall = std::sqrt(2.0 * std::abs(glm::dot(g, limits_.domain_hi - limits_.domain_lo)));
  limits_.max_speed = std::max(limits_.max_speed, speed_factor_ * fall);
}

HealthReport HealthMonitor::judge(HealthReport rep, std::uint64_t step, double time) {
  rep.step = step, rep.time = time;
  const double energy = rep.kinetic_energy + rep.potential_energy + rep.total_mass * lowest_potential_per_kg_;
  if (checks_ == 0) budget_ = energy;
  const double g = std::sqrt(glm::dot(limits_.gravity, limits_.gravity));
  const double allowed = (1.0 + tolerance_) * budget_ + tolerance_ * rep.total_mass * g * diameter_;
  // NaN energy is caught as a non-finite grain first; `!(energy <= allowed)` also stops on it.
  if (rep.ok() && !(energy <= allowed)) {
    rep.issue = HealthIssue::EnergyGrowth, rep.value = energy, rep.limit = allowed;
    rep.grain_id = rep.fastest_id, rep.position = rep.fastest_position;  // where the energy is
  }
  ++checks_;
  last_energy_ = energy;
  if (rep.ok()) good_step_ = step, good_time_ = time;
  return rep;
}

void HealthMonitor::check(Backend& backend, std::uint64_t step, double time) {
  if (!enabled_) return;
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t last_good_step = good_step_;
  const double last_good_time = good_time_;
  const HealthReport rep = judge(backend.check_health(limits_), step, time);
  if (!rep.ok()) throw InstabilityError(rep, last_good_step, last_good_time);
  backend.keep_checkpoint();
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void HealthMonitor::save(ByteWriter& out) const {
  out.put(limits_.domain_lo), out.put(limits_.domain_hi), out.put(limits_.max_speed);
  out.put<std::uint64_t>(limits_.walls.size());
  for (const Wall<double>& w : limits_.walls) out.put(w.slot_open);
  out.put(budget_), out.put(last_energy_), out.put(checks_), out.put(seconds_), out.put(good_step_),
      out.put(good_time_);
}

void HealthMonitor::restore(ByteReader& in) {
  in.get(limits_.domain_lo), in.get(limits_.domain_hi), in.get(limits_.max_speed);
  std::uint64_t walls = 0;
  in.get(walls);
  in.expect(walls, limits_.walls.size(), "walls of the stability check");
  for (Wall<double>& w : limits_.walls) in.get(w.slot_open);
  in.get(budget_), in.get(last_energy_), in.get(checks_), in.get(seconds_), in.get(good_step_), in.get(good_time_);
}

}  // namespace sg
