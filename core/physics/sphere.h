// Formulas of a solid sphere, SI units, and π: the one place for them, shared by the backends, the
// statistics, the scene checks and the renderer's meshes.
#pragma once

#include "core/physics/hd.h"

namespace sg {

inline constexpr double kPi = 3.14159265358979323846;

// m = ρ (4/3) π r³, kg (ρ in kg/m³, r in m), evaluated in this order by every caller.
template <class Real>
SG_HD Real sphere_mass(Real density, Real radius) {
  return density * Real(4.0) / Real(3.0) * Real(kPi) * radius * radius * radius;
}

// V = (4/3) π r³, m³.
template <class Real>
SG_HD Real sphere_volume(Real radius) {
  return Real(4.0 / 3.0 * kPi) * radius * radius * radius;
}

// Moment of inertia of a solid sphere, kg m²: I = (2/5) m r².
template <class Real>
SG_HD Real sphere_inertia(Real mass, Real radius) {
  return Real(0.4) * mass * radius * radius;
}

// ½ m v², J, from v² = |v|² (m²/s²).
template <class Real>
SG_HD Real translational_kinetic_energy(Real mass, Real speed2) {
  return Real(0.5) * mass * speed2;
}

// ½ I ω² = (1/5) m r² ω², J, from ω² = |ω|² (rad²/s²).
template <class Real>
SG_HD Real rotational_kinetic_energy(Real mass, Real radius, Real spin2) {
  return Real(0.2) * mass * radius * radius * spin2;
}

}  // namespace sg
