// Velocity-Verlet for translation and rotation of spheres, split into the parts a step is made of:
//   kick   v += (dt/2) F/m,  ω += (dt/2) T/I    (before and after the force evaluation)
//   drift  x += dt v
// The force F includes gravity m g; T is the sum of contact torques. I = (2/5) m r² (spheres).
#pragma once

#include "core/physics/hd.h"

namespace sg {

template <class Real>
SG_HD void verlet_kick(Vec3<Real>& velocity, Vec3<Real>& spin, const Vec3<Real>& force,
                       const Vec3<Real>& torque, Real inv_mass, Real inv_inertia, Real half_dt) {
  velocity += (half_dt * inv_mass) * force;
  spin += (half_dt * inv_inertia) * torque;
}

template <class Real>
SG_HD void verlet_drift(Vec3<Real>& position, const Vec3<Real>& velocity, Real dt) {
  position += dt * velocity;
}

}  // namespace sg
