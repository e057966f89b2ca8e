// Characteristic times that bound the DEM time step.
#pragma once

#include <cmath>

#include "core/physics/sphere.h"

namespace sg {

// Rayleigh time, s: T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), with G = E / (2(1+ν)) the shear modulus.
// The time a Rayleigh surface wave needs to cross a grain; dt is usually chosen as 0.1–0.3 T_R.
inline double rayleigh_time(double radius, double density, double youngs, double poisson) {
  const double shear = youngs / (2.0 * (1.0 + poisson));
  return kPi * radius * std::sqrt(density / shear) / (0.1631 * poisson + 0.8766);
}

// Duration of an elastic Hertz impact at normal approach speed v, s:
// t_c = 2.8683 (m*² / (R* E*² v))^{1/5}.
inline double hertz_contact_time(double eff_mass, double eff_radius, double eff_youngs, double speed) {
  return 2.8683 * std::pow(eff_mass * eff_mass / (eff_radius * eff_youngs * eff_youngs * speed), 0.2);
}

// Deepest mutual approach of an elastic Hertz impact, m: δ_max = (15 m* v² / (16 E* √R*))^{2/5}.
inline double hertz_max_overlap(double eff_mass, double eff_radius, double eff_youngs, double speed) {
  return std::pow(15.0 * eff_mass * speed * speed / (16.0 * eff_youngs * std::sqrt(eff_radius)), 0.4);
}

}  // namespace sg
