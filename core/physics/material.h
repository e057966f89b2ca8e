// Material properties of grains and walls, and the effective pair properties the contact law uses.
//
// The combination rules are those of Hertz–Mindlin in the standard effective-property form
// (LIGGGHTS `hertz tangential history`):
//   1/E* = (1−ν1²)/E1 + (1−ν2²)/E2,   1/G* = 2(2−ν1)(1+ν1)/E1 + 2(2−ν2)(1+ν2)/E2,
//   β = ln e / √(ln²e + π²).
// A rigid partner (a wall without elastic constants) contributes nothing to 1/E* and 1/G*.
#pragma once

#include <cmath>
#include <string>

#include "core/physics/hd.h"
#include "core/physics/restitution.h"
#include "core/physics/sphere.h"

namespace sg {

// One material as written in a scene file. SI units.
struct Material {
  std::string name;
  double youngs_modulus = 0.0;  // E, Pa
  double poisson_ratio = 0.0;   // ν, dimensionless, in (−1, 0.5)
  double density = 0.0;         // ρ, kg/m³ (grains only)
  double restitution = 0.5;     // e, normal coefficient of restitution in (0, 1]
  double friction = 0.5;        // μ, Coulomb sliding friction ≥ 0
  bool rigid = false;           // infinitely stiff and heavy (walls only): E and ν unused
};

// The properties of one pair of materials that the contact law needs, precomputed on the host.
template <class Real>
struct PairMaterial {
  Real effective_youngs = 0;  // E*, Pa
  Real effective_shear = 0;   // G*, Pa
  Real damping_beta = 0;      // β = ln e / √(ln²e + π²), ≤ 0 (0 for e = 1)
  Real friction = 0;          // μ of the pair
  // −2√(5/6) β √(2E*) and −2√(5/6) β √(8G*), Pa^½: the damping γ = coefficient × √(√(R*δ) m*), so that
  // a contact takes one square root for both dampings (contact_law.h). Set by with_damping().
  Real normal_damping = 0, tangential_damping = 0;
};

// The pair with its damping coefficients computed (in double) from E*, G* and β.
template <class Real>
PairMaterial<Real> with_damping(PairMaterial<Real> p) {
  const double c = -2.0 * std::sqrt(5.0 / 6.0) * static_cast<double>(p.damping_beta);
  p.normal_damping = static_cast<Real>(c * std::sqrt(2.0 * static_cast<double>(p.effective_youngs)));
  p.tangential_damping = static_cast<Real>(c * std::sqrt(8.0 * static_cast<double>(p.effective_shear)));
  return p;
}

// Compliance terms of one material: (1−ν²)/E and 2(2−ν)(1+ν)/E; zero for a rigid one.
inline double normal_compliance(const Material& m) {
  return m.rigid ? 0.0 : (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
}
inline double shear_compliance(const Material& m) {
  return m.rigid ? 0.0 : 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus;
}

// β from the restitution coefficient; e = 1 gives 0 (no damping).
inline double damping_beta_from_restitution(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPi * kPi);
}

// Effective properties of a pair; restitution and friction are the pair's (see scene docs for the
// mixing rule applied when a scene gives no [[material_pairs]] entry). β is chosen so that the normal
// law `model` rebounds at `restitution` (restitution.h).
template <class Real>
PairMaterial<Real> make_pair_material(const Material& a, const Material& b, double restitution, double friction,
                                      NormalForceModel model) {
  PairMaterial<Real> p;
  p.effective_youngs = static_cast<Real>(1.0 / (normal_compliance(a) + normal_compliance(b)));
  p.effective_shear = static_cast<Real>(1.0 / (shear_compliance(a) + shear_compliance(b)));
  p.damping_beta = static_cast<Real>(damping_beta_for(restitution, model));
  p.friction = static_cast<Real>(friction);
  return with_damping(p);
}

}  // namespace sg
