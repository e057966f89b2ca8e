// Hertz–Mindlin contact with tangential history — the one contact law of Sandglass.
//
// Both grain–grain and grain–wall contacts reduce to a ContactPoint (normal, overlap, relative velocity
// at the contact, effective radius and mass) and call hertz_mindlin(). The law, for overlap δ > 0:
//   S_n = 2E*√(R*δ),  S_t = 8G*√(R*δ)
//   F_n = (4/3)E*√R* δ^{3/2} − γ_n v_n,   γ_n = −2√(5/6) β √(S_n m*)
//   ξ  ← ξ rotated into the current tangent plane, then ξ += v_t dt
//   F_t = −S_t ξ − γ_t v_t,                γ_t = −2√(5/6) β √(S_t m*)
//   |F_t| ≤ μ|F_n|: when the cap is hit F_t is scaled onto it and the spring reset to ξ = −F_t/S_t.
// Torque on the grain: (−a n) × F_t with a its lever arm (the radius) and n pointing from the partner
// towards the grain.
//
// Attractive normal force: F_n = elastic − damping may turn negative (attractive) near separation. By
// default Sandglass forbids it (`clamp_normal` = true, F_n ≥ 0) and matches β to e numerically
// (restitution.h), so that grains rebound at e and friction (capped by μ|F_n|) never acts through an
// unphysical pull: that is what makes the spin and oblique benchmarks (Chung & Ooi 6, 7) come out
// right. physics.normal_force = "attractive" gives LIGGGHTS' default instead: F_n may be < 0 and
// β = ln e/√(ln²e+π²), which also rebounds at e but lets the attractive tail add ≈7 % of friction
// impulse at e = 0.5.
#pragma once

#include <cmath>

#include "core/physics/hd.h"
#include "core/physics/lanes.h"
#include "core/physics/material.h"

namespace sg {

// Geometry and kinematics of one contact, seen from the grain the force acts on.
template <class Real>
struct ContactPoint {
  Vec3<Real> normal;             // unit vector from the partner towards this grain
  Real overlap;                  // δ > 0, m
  Vec3<Real> relative_velocity;  // velocity of this grain's surface point relative to the partner's, m/s
  Real effective_radius;         // R*, m
  Real effective_mass;           // m*, kg
  Real lever_arm;                // distance from this grain's centre to the contact point, m
};

// Force and torque on the grain, the normal force (signed; > 0 repulsive) for diagnostics, and the
// tangential force.
template <class Real>
struct ContactForce {
  Vec3<Real> force;             // N
  Vec3<Real> torque;            // N m
  Real normal_force;            // N
  Vec3<Real> tangential_force;  // F_t, N: the partner's torque is (−r_partner n) × F_t
};

// The two roots every contact needs: √(R*δ) (m) for the stiffnesses S_n = 2E*√(R*δ), S_t = 8G*√(R*δ),
// and √(√(R*δ) m*) for both dampings (γ = PairMaterial::*_damping × it, material.h).
template <class Real>
struct ContactRoots {
  Real radius_overlap;  // √(R*δ), m
  Real damping;         // √(√(R*δ) m*), (m kg)^½
};

template <class Real>
SG_HD ContactRoots<Real> contact_roots(const ContactPoint<Real>& c) {
  ContactRoots<Real> r;
  r.radius_overlap = sqrt(c.effective_radius * c.overlap);
  r.damping = sqrt(r.radius_overlap * c.effective_mass);
  return r;
}

// (4/3)E*√R* δ^{3/2} − γ_n v_n (N, > 0 repulsive), optionally ≥ 0, for the normal velocity v_n (m/s).
template <class Real>
SG_HD Real hertz_normal_force(const ContactPoint<Real>& c, const PairMaterial<Real>& m, const ContactRoots<Real>& r,
                              Real v_n, bool clamp_normal) {
  // (4/3)E*√R* δ^{3/2} = (4/3)E* √(R*δ) δ
  Real f_n = Real(4) / Real(3) * m.effective_youngs * r.radius_overlap * c.overlap - m.normal_damping * r.damping * v_n;
  if (clamp_normal) f_n = select(f_n < Real(0), Real(0), f_n);
  return f_n;
}

// The normal force of the contact alone: all a frictionless contact needs.
template <class Real>
SG_HD Real hertz_normal_force(const ContactPoint<Real>& c, const PairMaterial<Real>& m, bool clamp_normal) {
  return hertz_normal_force(c, m, contact_roots(c), glm::dot(c.relative_velocity, c.normal), clamp_normal);
}

// Evaluate the contact and advance its tangential spring `spring` (m) by one step dt (s).
template <class Real>
SG_HD ContactForce<Real> hertz_mindlin(const ContactPoint<Real>& c, const PairMaterial<Real>& m, Vec3<Real>& spring,
                                       Real dt, bool clamp_normal) {
  const ContactRoots<Real> roots = contact_roots(c);
  const Real stiff_t = Real(8) * m.effective_shear * roots.radius_overlap;  // S_t, N/m
  const Real damp_t = m.tangential_damping * roots.damping;                 // γ_t, kg/s
  const Real v_n = glm::dot(c.relative_velocity, c.normal);
  const Real f_n = hertz_normal_force(c, m, roots, v_n, clamp_normal);

  // Tangential spring: project the stored spring onto the current tangent plane keeping its length
  // (the contact frame turns as the grains roll), then integrate the tangential slip.
  const Vec3<Real> v_t = c.relative_velocity - v_n * c.normal;
  const Real old_len2 = glm::dot(spring, spring);
  spring -= glm::dot(spring, c.normal) * c.normal;
  const Real new_len2 = glm::dot(spring, spring);
  const auto turned = new_len2 > Real(0);
  if (any(turned)) spring *= select(turned, sqrt(old_len2 / new_len2), Real(1));
  spring += v_t * dt;

  Vec3<Real> f_t = -stiff_t * spring - damp_t * v_t;
  const Real f_t_max = m.friction * fabs(f_n);
  const Real f_t_len2 = glm::dot(f_t, f_t);
  const auto sliding = f_t_len2 > f_t_max * f_t_max;
  if (any(sliding)) {
    // Sliding: F_t on the Coulomb cap along the trial direction, spring carries it alone.
    f_t *= select(sliding, f_t_max / sqrt(f_t_len2), Real(1));
    spring = select(sliding, f_t * (Real(-1) / stiff_t), spring);
  }

  ContactForce<Real> out;
  out.force = f_n * c.normal + f_t;
  out.torque = glm::cross(-c.lever_arm * c.normal, f_t);
  out.normal_force = f_n;
  out.tangential_force = f_t;
  return out;
}

// Grains at distance² dist2 (m²) whose radii add up to `reach` (m) touch (NaN positions touch, so
// that a blow-up spreads to the stability check instead of hiding).
template <class Real>
SG_HD bool spheres_touch(Real dist2, Real reach) {
  return !(dist2 >= reach * reach || dist2 == Real(0));
}

// The contact point of grains i and j that touch (spheres_touch), from i's side, for d = xi − xj.
// Written so that swapping i and j negates every vector exactly, which keeps Newton's third law to the
// last bit although each side evaluates the pair itself. kSpin = false: the grains do not spin
// (physics.rotation = false); wi and wj are not read, and the relative velocity is that of the centres
// — what the general form gives for ω = 0.
template <class Real, bool kSpin = true>
SG_HD void touching_grains(const Vec3<Real>& d, Real dist2, const Vec3<Real>& vi, const Vec3<Real>& wi, Real ri,
                           Real mi, const Vec3<Real>& vj, const Vec3<Real>& wj, Real rj, Real mj,
                           ContactPoint<Real>& out) {
  const Real reach = ri + rj;
  const Real dist = sqrt(dist2);
  out.normal = d * (Real(1) / dist);  // one division, not three
  out.overlap = reach - dist;
  // Surface velocities at the contact point: i's point is at −ri n, j's at +rj n from their centres.
  if constexpr (kSpin) {
    const Vec3<Real> surf_i = vi + glm::cross(wi, -ri * out.normal);
    const Vec3<Real> surf_j = vj + glm::cross(wj, rj * out.normal);
    out.relative_velocity = surf_i - surf_j;
  } else {
    out.relative_velocity = vi - vj;
  }
  // R* = ri rj / (ri + rj), m* = mi mj / (mi + mj) through one division; symmetric in i and j.
  const Real mass_sum = mi + mj;
  const Real inv = Real(1) / (reach * mass_sum);
  out.effective_radius = ri * rj * mass_sum * inv;
  out.effective_mass = mi * mj * reach * inv;
  out.lever_arm = ri;
}

// Contact between grain i and grain j, from i's side. Returns false (and leaves `out` untouched) when
// the spheres do not overlap.
template <class Real, bool kSpin = true>
SG_HD bool grain_grain_contact(const Vec3<Real>& xi, const Vec3<Real>& vi, const Vec3<Real>& wi, Real ri, Real mi,
                               const Vec3<Real>& xj, const Vec3<Real>& vj, const Vec3<Real>& wj, Real rj, Real mj,
                               ContactPoint<Real>& out) {
  const Vec3<Real> d = xi - xj;
  const Real dist2 = glm::dot(d, d);
  if (!spheres_touch(dist2, ri + rj)) return false;
  touching_grains<Real, kSpin>(d, dist2, vi, wi, ri, mi, vj, wj, rj, mj, out);
  return true;
}

}  // namespace sg
