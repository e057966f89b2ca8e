#include "core/scene/time_step.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/physics/damped_impact.h"
#include "core/physics/material.h"
#include "core/physics/restitution.h"
#include "core/physics/sphere.h"
#include "core/physics/timestep.h"

namespace sg {

namespace {

// Smallest radius in use for each material (+inf if unused).
std::vector<double> smallest_radius_per_material(const Scene& s) {
  std::vector<double> r(s.materials.size(), std::numeric_limits<double>::infinity());
  for (const auto& g : s.grains) r[g.material] = std::min(r[g.material], g.radius);
  if (s.hopper) {
    const int m = s.hopper->grain_material;
    r[m] = std::min(r[m], 0.5 * s.hopper->sizes.smallest());
  }
  return r;
}

double derived_impact_speed(const Scene& s, std::string& source) {
  const double g = std::sqrt(glm::dot(s.gravity, s.gravity));
  if (s.hopper) {
    source = "free fall from the hopper top, sqrt(2 |g| H)";
    return std::sqrt(2.0 * g * s.hopper->height);
  }
  double vmax = 0, zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (const auto& gr : s.grains) {
    vmax = std::max(vmax, std::sqrt(glm::dot(gr.velocity, gr.velocity)));
    zmin = std::min(zmin, gr.position.z);
    zmax = std::max(zmax, gr.position.z);
  }
  const double fall = s.grains.empty() ? 0.0 : std::sqrt(2.0 * g * (zmax - zmin));
  source = "twice the fastest initial grain speed, or free fall over the grains' height span";
  return std::max(2.0 * vmax, fall);
}

// One contact of the scene: grain a (radius ra, m) against grain b (rb) or, with rb = 0, a wall.
struct PairLimit {
  double dt = std::numeric_limits<double>::infinity();
  double zeta = 0;
  std::string pair;
};

PairLimit pair_limit(const Scene& s, int a, double ra, int b, double rb, bool wall, double speed) {
  const Material& ma = s.materials[a];
  const Material& mb = s.materials[b];
  const PairMaterial<double> p = make_pair_material<double>(ma, mb, s.pair_e(a, b), s.pair_mu(a, b), s.normal_model);
  const double m_a = sphere_mass(ma.density, ra);
  const double eff_mass = wall ? m_a : m_a * sphere_mass(mb.density, rb) / (m_a + sphere_mass(mb.density, rb));
  const double eff_radius = wall ? ra : ra * rb / (ra + rb);
  // The normal stiffness S_n = 2E*√(R*δ) at the deepest overlap of an impact at `speed`, damped.
  const double overlap = hertz_max_overlap(eff_mass, eff_radius, p.effective_youngs, speed) *
                         damped_overlap_ratio(p.damping_beta, s.normal_model);
  const double s_n = 2.0 * p.effective_youngs * std::sqrt(eff_radius * overlap);
  // γ_n = 2√(5/6)|β|√(S_n m*) (material.h), so ζ = √(5/6)|β| at any overlap. The tangential mode is
  // not judged: its force is capped at μ|F_n|, so its dashpot cannot outgrow the normal force
  // (docs/physics.md).
  const double zeta = std::sqrt(5.0 / 6.0) * std::abs(p.damping_beta);
  const double omega = std::sqrt(s_n / eff_mass);
  return {damped_step_limit(zeta) / omega, zeta, ma.name + "–" + mb.name};
}

// The smallest stable step over the pairs that can touch: every two grain materials, and every grain
// material against every wall material.
void stable_step(const Scene& s, const std::vector<double>& rmin, double speed, TimeStepReport& rep) {
  rep.stable_dt = std::numeric_limits<double>::infinity();
  const std::size_t n = s.materials.size();
  if (!(speed > 0) || !std::isfinite(speed) || s.pair_restitution.size() < n * n || s.pair_friction.size() < n * n)
    return;
  std::vector<char> wall_material(s.materials.size(), 0);
  for (const auto& w : s.walls)
    if (w.material >= 0 && w.material < static_cast<int>(s.materials.size())) wall_material[w.material] = 1;
  auto take = [&rep](const PairLimit& l) {
    if (l.dt < rep.stable_dt) rep.stable_dt = l.dt, rep.stable_damping_ratio = l.zeta, rep.stable_dt_pair = l.pair;
  };
  for (std::size_t a = 0; a < s.materials.size(); ++a) {
    if (!std::isfinite(rmin[a]) || s.materials[a].rigid || !(s.materials[a].density > 0)) continue;
    for (std::size_t b = a; b < s.materials.size(); ++b)
      if (std::isfinite(rmin[b]) && !s.materials[b].rigid && s.materials[b].density > 0)
        take(pair_limit(s, static_cast<int>(a), rmin[a], static_cast<int>(b), rmin[b], false, speed));
    for (std::size_t w = 0; w < s.materials.size(); ++w)
      if (wall_material[w]) take(pair_limit(s, static_cast<int>(a), rmin[a], static_cast<int>(w), 0.0, true, speed));
  }
}

}  // namespace

TimeStepReport compute_time_step(const Scene& s) {
  TimeStepReport rep;
  const auto rmin = smallest_radius_per_material(s);
  rep.rayleigh_time = std::numeric_limits<double>::infinity();
  int mat = -1;
  for (std::size_t m = 0; m < s.materials.size(); ++m) {
    if (!std::isfinite(rmin[m])) continue;
    const Material& mm = s.materials[m];
    const double tr = rayleigh_time(rmin[m], mm.density, mm.youngs_modulus, mm.poisson_ratio);
    if (tr < rep.rayleigh_time) rep.rayleigh_time = tr, mat = static_cast<int>(m);
  }
  if (s.expected_impact_speed > 0) {
    rep.impact_speed = s.expected_impact_speed;
    rep.impact_speed_source = "scene";
  } else {
    rep.impact_speed = derived_impact_speed(s, rep.impact_speed_source);
  }
  if (mat >= 0 && rep.impact_speed > 0) {
    // Two of the smallest grains of the stiffest-limited material, head on.
    const Material& mm = s.materials[mat];
    const double r = rmin[mat];
    const double mass = sphere_mass(mm.density, r);
    const double e_star = 1.0 / (2.0 * normal_compliance(mm));
    rep.contact_time = hertz_contact_time(0.5 * mass, 0.5 * r, e_star, rep.impact_speed);
  }
  stable_step(s, rmin, rep.impact_speed, rep);
  rep.dt = s.dt > 0 ? s.dt : s.dt_fraction * rep.rayleigh_time;
  if (std::isfinite(rep.rayleigh_time)) rep.dt_over_rayleigh = rep.dt / rep.rayleigh_time;
  if (rep.contact_time > 0) rep.dt_over_contact = rep.dt / rep.contact_time;
  return rep;
}

double damped_step_limit(double zeta) { return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta); }

void set_dt_fraction(Scene& scene, double fraction) {
  scene.dt = 0;
  scene.dt_fraction = fraction;
  scene.dt = compute_time_step(scene).dt;
}

}  // namespace sg
