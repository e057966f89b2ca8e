// The force on one grain, written once for both backends. The per-pair physics (listed_contact) and a
// grain's walls (wall_contacts) serve both force loops:
//  * CUDA: grain_forces() for every grain, one grain per thread, over a full list (i lists j and j
//    lists i): each grain writes only its own force, torque and contact count, so no atomics are
//    needed and the sum has the same order in every run.
//  * CPU (cpu_forces.cpp): a half list, each pair evaluated once and written to both grains, in slab
//    phases that keep the order of every grain's sum fixed for any thread count (half_list.h). A
//    pair's two sides are exact negatives (contact_law.h), so the two lists give the same terms, summed
//    in another order.
// A new contact term is added here, once.
#pragma once

#include <cstdint>

#include "core/neighbor/neighbor_build.h"
#include "core/physics/contact_law.h"
#include "core/physics/material.h"
#include "core/physics/wall.h"
#include "core/state/grain_arrays.h"

namespace sg {

// Everything the force routine reads besides the grains, the list row and the wall springs.
template <class Real>
struct GrainForceModel {
  Vec3<Real> gravity{0, 0, 0};  // m/s²
  Real dt = 0;                  // s (advances the tangential springs)
  bool clamp_normal = false;    // no attractive normal force (NormalForceModel::NonAttractive)
  int n_materials = 0;
  const PairMaterial<Real>* grain_pairs = nullptr;  // [material_i * n_materials + material_j]
  int n_walls = 0;
  const Wall<Real>* walls = nullptr;               // (n_walls)
  const PairMaterial<Real>* wall_pairs = nullptr;  // [grain material * n_walls + wall]
  Real plane_y = 0;                                // kPlanar: the plane every grain is in, m
};

// The tangential springs of one grain with each wall: spring of wall w at [w * stride].
template <class Real>
struct WallSprings {
  Vec3<Real>* spring = nullptr;
  int stride = 1;
};

// Grain i as the contact routines read it (the variant's components only).
template <class Real>
struct GrainAtContact {
  Vec3<Real> x, v, w;  // centre (y = 0 in a plane), velocity, spin
  Vec3<Real> x_wall;   // the centre as the walls see it (at the plane's y in a plane)
  Real r, m;           // radius, mass
  int material;
};

// From the grain's vectors as position_of, velocity_of and spin_of give them (w is read only with
// spin), radius, mass and material: a loop that keeps them elsewhere (the CPU's GrainRows).
template <class Real, bool kSpin, bool kPlanar>
SG_HD GrainAtContact<Real> grain_at_contact(const Vec3<Real>& x, const Vec3<Real>& v, const Vec3<Real>& w, Real r,
                                            Real m, int material, const GrainForceModel<Real>& p) {
  GrainAtContact<Real> a;
  a.x = x, a.v = v, a.w = kSpin ? w : Vec3<Real>{0, 0, 0};
  a.x_wall = kPlanar ? Vec3<Real>{a.x.x, p.plane_y, a.x.z} : a.x;
  a.r = r, a.m = m, a.material = material;
  return a;
}
template <class Real, bool kSpin, bool kPlanar>
SG_HD GrainAtContact<Real> grain_at_contact(const GrainArrays<Real>& g, int i, const GrainForceModel<Real>& p) {
  // read the grain (MEM: 11 words; no spin 8, 2D 6)
  return grain_at_contact<Real, kSpin, kPlanar>(position_of<kPlanar>(g, i), velocity_of<kPlanar>(g, i),
                                                spin_of<kSpin, kPlanar>(g, i), g.radius[i], g.mass[i], g.material[i],
                                                p);
}

// The force of a pair that touches, from a's side, given its contact point c (touching_grains), with
// its tangential spring `spring` (a's side) advanced: `force` acts on a (−force on j), torque_a and
// torque_j (with spin) on each; rj is j's radius. The per-pair physics of both backends' force loops,
// for a scalar Real and for the CPU's Lanes (core/physics/lanes.h) alike.
template <class Real, bool kFriction, bool kSpin>
SG_HD void touching_pair(const ContactPoint<Real>& c, const PairMaterial<Real>& pm, Real rj, Real dt, bool clamp_normal,
                         Vec3<Real>& spring, Vec3<Real>& force, Vec3<Real>& torque_a, Vec3<Real>& torque_j) {
  if constexpr (!kFriction) {
    force = hertz_normal_force(c, pm, clamp_normal) * c.normal;
  } else {
    const auto f = hertz_mindlin(c, pm, spring, dt, clamp_normal);
    force = f.force;
    if constexpr (kSpin) {
      torque_a = f.torque;
      // j's side: its normal is −n and its tangential force −F_t, so (−r_j(−n)) × (−F_t) = (−r_j n) × F_t.
      torque_j = glm::cross(-rj * c.normal, f.tangential_force);
    }
  }
}

// The contact of grain a with its listed partner j, whose entry holds the tangential spring `spring`
// (a's side; reset to 0 when the grains part). Returns false when they do not touch; else `force` is
// the force on a (−force acts on j) and, with spin, torque_a and torque_j the torques on each.
template <class Real, bool kFriction, bool kSpin, bool kPlanar>
SG_HD bool listed_contact(const GrainArrays<Real>& g, const GrainAtContact<Real>& a, int j, Vec3<Real>* spring,
                          const GrainForceModel<Real>& p, Vec3<Real>& force, Vec3<Real>& torque_a,
                          Vec3<Real>& torque_j) {
  // read the partner (MEM: 11 words; no spin 8, 2D 6 or 7; mostly from cache: partners are near in
  // memory once the CUDA backend has sorted the grains by cell), all of it before the test: on the GPU
  // the loads then wait once, not twice (measured: the forces kernel took 16 % longer with the
  // velocities, spins and pair material read after the test)
  const Vec3<Real> d = a.x - position_of<kPlanar>(g, j);
  const Vec3<Real> vj = velocity_of<kPlanar>(g, j), wj = spin_of<kSpin, kPlanar>(g, j);
  const Real rj = g.radius[j], mj = g.mass[j];
  const PairMaterial<Real>& pm = p.grain_pairs[a.material * p.n_materials + g.material[j]];
  const Real dist2 = glm::dot(d, d);
  if (!spheres_touch(dist2, a.r + rj)) {
    if constexpr (kFriction) *spring = Vec3<Real>{0, 0, 0};  // the contact opened: its history is dropped
    return false;
  }
  ContactPoint<Real> c;
  touching_grains<Real, kSpin>(d, dist2, a.v, a.w, a.r, a.m, vj, wj, rj, mj, c);
  // read and write the spring (MEM: 6 words)
  Vec3<Real> s{0, 0, 0};
  if constexpr (kFriction) s = *spring;
  touching_pair<Real, kFriction, kSpin>(c, pm, rj, p.dt, p.clamp_normal, s, force, torque_a, torque_j);
  if constexpr (kFriction) *spring = s;
  return true;
}

// Bit w (w < 32) set: wall w lies within `reach` (m) of the surface of a grain of radius r centred at
// x. A grain that has moved less than `reach` since then can touch no other wall: its force loop may
// skip them (their springs are 0 since the grain last left them).
template <class Real>
SG_HD std::uint32_t walls_within(const GrainForceModel<Real>& p, const Vec3<Real>& x, Real r, Real reach) {
  std::uint32_t near = 0;
  const Vec3<Real> still{0, 0, 0};
  for (int w = 0; w < p.n_walls && w < 32; ++w) {
    ContactPoint<Real> c;
    if (grain_wall_contact<Real, false>(p.walls[w], x, still, still, r + reach, Real(1), c)) near |= 1u << w;
  }
  return near;
}

// Whether grain a touches wall w of the model, and then its contact point c (the geometry of a wall
// contact for both backends' loops: wall_contacts here, the CPU's walls in lanes).
template <class Real, bool kSpin>
SG_HD bool touches_wall(const GrainAtContact<Real>& a, const GrainForceModel<Real>& p, int w, ContactPoint<Real>& c) {
  return grain_wall_contact<Real, kSpin>(p.walls[w], a.x_wall, a.v, a.w, a.r, a.m, c);
}

// The force of a grain–wall contact that touches (touches_wall) with its tangential spring
// `spring` advanced: `force` on the grain and, with spin, `torque`. The per-contact physics of the
// walls for both backends, for a scalar Real and for the CPU's Lanes alike.
template <class Real, bool kFriction, bool kSpin>
SG_HD void touching_wall(const ContactPoint<Real>& c, const PairMaterial<Real>& pm, Real dt, bool clamp_normal,
                         Vec3<Real>& spring, Vec3<Real>& force, Vec3<Real>& torque) {
  if constexpr (!kFriction) {
    force = hertz_normal_force(c, pm, clamp_normal) * c.normal;
  } else {
    const auto f = hertz_mindlin(c, pm, spring, dt, clamp_normal);
    force = f.force;
    if constexpr (kSpin) torque = f.torque;
  }
}

// Adds the force and torque of each wall grain a touches; returns how many it touches. `near`: the
// walls (bit w) that can touch it (walls_within); walls from the 33rd on are always looked at.
template <class Real, bool kFriction, bool kSpin>
SG_HD int wall_contacts(const GrainAtContact<Real>& a, WallSprings<Real> walls, const GrainForceModel<Real>& p,
                        Vec3<Real>& force, Vec3<Real>& torque, std::uint32_t near = ~0u) {
  int contacts = 0;
  for (int w = 0; w < p.n_walls; ++w) {
    if (w < 32 && !((near >> w) & 1u)) continue;
    ContactPoint<Real> c;
    const bool touching = touches_wall<Real, kSpin>(a, p, w, c);
    const PairMaterial<Real>& pm = p.wall_pairs[a.material * p.n_walls + w];
    if (!touching) {
      if constexpr (kFriction) walls.spring[w * walls.stride] = Vec3<Real>{0, 0, 0};
      continue;
    }
    Vec3<Real> spring{0, 0, 0}, f, t{0, 0, 0};
    if constexpr (kFriction) spring = walls.spring[w * walls.stride];
    touching_wall<Real, kFriction, kSpin>(c, pm, p.dt, p.clamp_normal, spring, f, t);
    if constexpr (kFriction) walls.spring[w * walls.stride] = spring;
    force += f, ++contacts;
    if constexpr (kSpin) torque += t;
  }
  return contacts;
}

// Writes the components of a force and torque that the variant computes (the others keep the value
// given at upload and relocation: 0, or m g_y).
template <class Real, bool kSpin, bool kPlanar>
SG_HD void store_force(const GrainArrays<Real>& g, int i, const Vec3<Real>& force, const Vec3<Real>& torque) {
  // write the force and torque (MEM: 6 words; 2D 3, no spin 3 or 2)
  g.fx[i] = force.x, g.fz[i] = force.z;
  if constexpr (!kPlanar) g.fy[i] = force.y;
  if constexpr (kSpin) {
    g.ty[i] = torque.y;
    if constexpr (!kPlanar) g.tx[i] = torque.x, g.tz[i] = torque.z;
  }
}

// Grain i's force, torque and contact count from its list row and the walls. The variants (chosen
// at compile time for what a scene uses, core/backend/step_variant.h):
//  kFriction = false: μ = 0 everywhere; only the normal force acts, no spring is read or written.
//  kSpin = false: spins are not read and torques not summed (grain_grain_contact / grain_wall_contact
//    <Real, false> take the centre velocities as the relative velocity).
//  kPlanar: y, v_y, ω_x, ω_z are not read (grain–grain geometry with y = 0 for both grains: only
//    differences enter, exactly 0 in y; the walls see the grain at the plane's y).
// Components a variant does not compute (F_y in a plane, the torques without spin) are not written:
// they keep the value given at upload and relocation (0, or m g_y).
template <class Real, bool kFriction, bool kSpin, bool kPlanar>
SG_HD_LOOP_BODY void grain_forces(const GrainArrays<Real>& g, int i, const NeighborRow<Real>& row,
                                  WallSprings<Real> walls, const GrainForceModel<Real>& p) {
  static_assert(kFriction || !kSpin, "the frictionless loop has no spin");
  const GrainAtContact<Real> a = grain_at_contact<Real, kSpin, kPlanar>(g, i, p);
  Vec3<Real> force = a.m * p.gravity, torque{0, 0, 0};
  int contacts = 0;
  for (int k = 0; k < row.count; ++k) {
    const int e = k * row.stride;
    Vec3<Real> f, t_i, t_j;
    if (listed_contact<Real, kFriction, kSpin, kPlanar>(g, a, row.partner[e], row.spring + e, p, f, t_i, t_j)) {
      force += f, ++contacts;
      if constexpr (kSpin) torque += t_i;
    }
  }
  contacts += wall_contacts<Real, kFriction, kSpin>(a, walls, p, force, torque);
  store_force<Real, kSpin, kPlanar>(g, i, force, torque);
  g.contacts[i] = contacts;
}

}  // namespace sg
