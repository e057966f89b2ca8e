// The force on one grain, written once for both backends: the OpenMP loop of the CPU backend and the
// force kernel of the CUDA backend call grain_forces() for every grain (one grain per thread), with
// their own storage of the list row and the wall springs. A new contact term is added here, once.
//
// Each grain sums gravity, the contact law of each overlapping listed neighbour (in list order) and of
// each touching wall, and writes only its own force, torque and contact count: the list is full (i
// lists j and j lists i), so no atomics are needed and the sum is the same for any thread count.
#pragma once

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
  // read the grain (MEM: 11 words; no spin 8, 2D 6)
  const Vec3<Real> xi = position_of<kPlanar>(g, i), vi = velocity_of<kPlanar>(g, i);
  const Vec3<Real> wi = spin_of<kSpin, kPlanar>(g, i);
  const Vec3<Real> xi_wall = kPlanar ? Vec3<Real>{xi.x, p.plane_y, xi.z} : xi;
  const Real ri = g.radius[i], mi = g.mass[i];
  const int mat_i = g.material[i];
  Vec3<Real> force = mi * p.gravity, torque{0, 0, 0};
  int contacts = 0;
  for (int k = 0; k < row.count; ++k) {
    const int e = k * row.stride;
    const int j = row.partner[e];
    // read the partner (MEM: 11 words; no spin 8, 2D 6 or 7; mostly from cache: partners are near in
    // memory once the CUDA backend has sorted the grains by cell)
    ContactPoint<Real> c;
    const bool touching = grain_grain_contact<Real, kSpin>(xi, vi, wi, ri, mi, position_of<kPlanar>(g, j),
                                                           velocity_of<kPlanar>(g, j), spin_of<kSpin, kPlanar>(g, j),
                                                           g.radius[j], g.mass[j], c);
    const PairMaterial<Real>& pm = p.grain_pairs[mat_i * p.n_materials + g.material[j]];
    if constexpr (!kFriction) {
      if (touching) force += hertz_normal_force(c, pm, p.clamp_normal) * c.normal, ++contacts;
      continue;
    }
    if (!touching) {
      row.spring[e] = Vec3<Real>{0, 0, 0};  // the contact opened: its history is dropped
      continue;
    }
    // read and write the spring (MEM: 6 words)
    Vec3<Real> spring = row.spring[e];
    const auto f = hertz_mindlin(c, pm, spring, p.dt, p.clamp_normal);
    row.spring[e] = spring;
    force += f.force, ++contacts;
    if constexpr (kSpin) torque += f.torque;
  }
  for (int w = 0; w < p.n_walls; ++w) {
    ContactPoint<Real> c;
    const bool touching = grain_wall_contact<Real, kSpin>(p.walls[w], xi_wall, vi, wi, ri, mi, c);
    const PairMaterial<Real>& pm = p.wall_pairs[mat_i * p.n_walls + w];
    if constexpr (!kFriction) {
      if (touching) force += hertz_normal_force(c, pm, p.clamp_normal) * c.normal, ++contacts;
      continue;
    }
    Vec3<Real>& spring_slot = walls.spring[w * walls.stride];
    if (!touching) {
      spring_slot = Vec3<Real>{0, 0, 0};
      continue;
    }
    Vec3<Real> spring = spring_slot;
    const auto f = hertz_mindlin(c, pm, spring, p.dt, p.clamp_normal);
    spring_slot = spring;
    force += f.force, ++contacts;
    if constexpr (kSpin) torque += f.torque;
  }
  // write the force, torque and contacts (MEM: 7 words; 2D 4, no spin 4 or 3)
  g.fx[i] = force.x, g.fz[i] = force.z;
  if constexpr (!kPlanar) g.fy[i] = force.y;
  if constexpr (kSpin) {
    g.ty[i] = torque.y;
    if constexpr (!kPlanar) g.tx[i] = torque.x, g.tz[i] = torque.z;
  }
  g.contacts[i] = contacts;
}

}  // namespace sg
