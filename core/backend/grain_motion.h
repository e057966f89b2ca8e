// The motion of one grain in a velocity-Verlet step, written once for both backends (the CPU
// backend's OpenMP loops and the CUDA backend's kick–drift and relocation kernels call these): the
// half kicks, the drift with the displacement that triggers a neighbour rebuild, and the relocation
// of a recycled grain.
#pragma once

#include "core/physics/integrator.h"
#include "core/physics/sphere.h"
#include "core/state/grain_arrays.h"

namespace sg {

// 1/m (1/kg) and 1/I (1/(kg m²); 0 where the spin is not integrated) of a grain of mass m (kg) and
// radius r (m), as the kicks use them.
template <class Real>
struct InverseMass {
  Real mass, inertia;
};
template <class Real, bool kSpin>
SG_HD InverseMass<Real> inverse_mass(Real m, Real r, bool rotation) {
  return {Real(1) / m, kSpin && rotation ? Real(1) / sphere_inertia(m, r) : Real(0)};
}

// `half_kicks` (1 or 2) kicks v += half_dt F/m, ω += half_dt T/I of grain i under the force F and
// torque T given (N, N m; the components the variant reads), stored; returns the new
// velocity as the variant sees it (v_y = 0 in a plane). Two half kicks stay two additions: one kick by
// dt would round otherwise (the CUDA backend fuses the closing half kick of a step with the opening
// one of the next; the trajectory must not depend on where a run of steps begins and ends).
// kSpin = false leaves ω as it is (rotation off, or no torques: μ = 0); kPlanar changes only v_x, v_z
// and ω_y. `rotation` = false (physics.rotation) integrates ω with 1/I = 0 in every variant. This form
// takes the inverse mass (inverse_mass) from its caller, which may keep it between steps.
template <class Real, bool kSpin, bool kPlanar>
SG_HD_LOOP_BODY Vec3<Real> kick_grain(const GrainArrays<Real>& g, int i, const Vec3<Real>& force_in,
                                      const Vec3<Real>& torque_in, InverseMass<Real> inv, Real half_dt,
                                      int half_kicks) {
  // read velocity (MEM: 3 words; 2D 2) and spin (3 words; 2D 1)
  Vec3<Real> v = velocity_of<kPlanar>(g, i), w = spin_of<kSpin, kPlanar>(g, i);
  const Vec3<Real> force{force_in.x, kPlanar ? Real(0) : force_in.y, force_in.z};
  Vec3<Real> torque{0, 0, 0};
  if constexpr (kSpin) torque = kPlanar ? Vec3<Real>{0, torque_in.y, 0} : torque_in;
  const Real inv_m = inv.mass, inv_inertia = inv.inertia;
  verlet_kick(v, w, force, torque, inv_m, inv_inertia, half_dt);
  if (half_kicks == 2) verlet_kick(v, w, force, torque, inv_m, inv_inertia, half_dt);
  g.vx[i] = v.x, g.vz[i] = v.z;
  if constexpr (!kPlanar) g.vy[i] = v.y;
  if constexpr (kSpin) {
    g.wy[i] = w.y;
    if constexpr (!kPlanar) g.wx[i] = w.x, g.wz[i] = w.z;
  }
  return v;
}
template <class Real, bool kSpin, bool kPlanar>
SG_HD_LOOP_BODY Vec3<Real> kick_grain(const GrainArrays<Real>& g, int i, const Vec3<Real>& force_in,
                                      const Vec3<Real>& torque_in, Real half_dt, int half_kicks, bool rotation) {
  // read mass and radius (MEM: 2 words; no spin 1)
  const InverseMass<Real> inv = inverse_mass<Real, kSpin>(g.mass[i], kSpin ? g.radius[i] : Real(0), rotation);
  return kick_grain<Real, kSpin, kPlanar>(g, i, force_in, torque_in, inv, half_dt, half_kicks);
}
// The same with the force and torque of the grain's arrays (as store_force left them).
template <class Real, bool kSpin, bool kPlanar>
SG_HD_LOOP_BODY Vec3<Real> kick_grain(const GrainArrays<Real>& g, int i, Real half_dt, int half_kicks, bool rotation) {
  // read the force (MEM: 3 words; 2D 2) and torque (3 words; 2D 1)
  const Vec3<Real> force{g.fx[i], kPlanar ? Real(0) : g.fy[i], g.fz[i]};
  Vec3<Real> torque{0, 0, 0};
  if constexpr (kSpin) torque = kPlanar ? Vec3<Real>{0, g.ty[i], 0} : Vec3<Real>{g.tx[i], g.ty[i], g.tz[i]};
  return kick_grain<Real, kSpin, kPlanar>(g, i, force, torque, half_dt, half_kicks, rotation);
}

// x += dt v for grain i (v as kick_grain returns it), stored; returns the squared distance from the
// position at the last rebuild, m² (a rebuild is due once it exceeds the trigger²).
template <class Real, bool kPlanar>
SG_HD_LOOP_BODY Real drift_grain(const GrainArrays<Real>& g, int i, const Vec3<Real>& v, Real dt) {
  // read the position and the reference (MEM: 6 words, 3 written; 2D 4 and 2)
  Vec3<Real> x = position_of<kPlanar>(g, i);
  verlet_drift(x, v, dt);
  g.x[i] = x.x, g.z[i] = x.z;
  if constexpr (!kPlanar) g.y[i] = x.y;
  const Vec3<Real> d = x - Vec3<Real>{g.x_ref[i], kPlanar ? Real(0) : g.y_ref[i], g.z_ref[i]};
  return glm::dot(d, d);
}

// Puts grain i at `position` at rest, feeling only gravity until the next force evaluation, with no
// contact history: its wall springs (n_walls at [w * wall_stride]) are zeroed and its list springs are
// dropped at the next rebuild (reset).
template <class Real>
SG_HD void relocate_grain(const GrainArrays<Real>& g, int i, const Vec3<Real>& position, const Vec3<Real>& gravity,
                          Vec3<Real>* wall_spring, int wall_stride, int n_walls) {
  g.x[i] = position.x, g.y[i] = position.y, g.z[i] = position.z;
  g.vx[i] = g.vy[i] = g.vz[i] = Real(0);
  g.wx[i] = g.wy[i] = g.wz[i] = Real(0);
  const Real m = g.mass[i];
  g.fx[i] = m * gravity.x, g.fy[i] = m * gravity.y, g.fz[i] = m * gravity.z;
  g.tx[i] = g.ty[i] = g.tz[i] = Real(0);
  g.contacts[i] = 0;
  g.reset[i] = 1;
  for (int w = 0; w < n_walls; ++w) wall_spring[w * wall_stride] = Vec3<Real>{0, 0, 0};
}

}  // namespace sg
