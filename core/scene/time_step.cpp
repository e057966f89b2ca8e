#include "core/scene/time_step.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/physics/timestep.h"
#include "core/physics/sphere.h"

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
  rep.dt = s.dt > 0 ? s.dt : s.dt_fraction * rep.rayleigh_time;
  if (std::isfinite(rep.rayleigh_time)) rep.dt_over_rayleigh = rep.dt / rep.rayleigh_time;
  if (rep.contact_time > 0) rep.dt_over_contact = rep.dt / rep.contact_time;
  return rep;
}

void set_dt_fraction(Scene& scene, double fraction) {
  scene.dt = 0;
  scene.dt_fraction = fraction;
  scene.dt = compute_time_step(scene).dt;
}

}  // namespace sg
