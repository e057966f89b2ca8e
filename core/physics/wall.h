// Wall geometry and the grain–wall contact. Walls are infinitely heavy and do not move.
//
// Two kinds:
//  * Plane: the half-space boundary through `origin` with unit `normal` pointing into the domain. It is
//    one-sided: a grain whose centre has crossed the plane is still pushed back (no tunnelling).
//  * Rectangle: a finite plate, centre `origin`, in-plane unit axes `axis_u`, `axis_v`, half extents
//    `half_u`, `half_v`. It is two-sided: the contact is with the closest point of the plate, so its
//    edges act as well. An optional centred slot of half width `slot_half_width` along u, spanning the
//    whole v extent, makes it the flat bottom of a hopper with its outlet; while `slot_open` is false the
//    plate is whole (the closed outlet).
//  * Disc: a flat round plate, centre `origin`, unit `normal`, radius `half_u`, with an optional centred
//    round hole of radius `slot_half_width` while `slot_open` (the bottom of a cylindrical silo with its
//    outlet). Two-sided like the rectangle, so the rim of the hole acts as an edge.
//  * Cylinder: the inside of an infinite circular cylinder, axis through `origin` along unit `normal`,
//    radius `half_u`; grains live inside. One-sided: a grain whose centre crossed the wall is pushed back.
#pragma once

#include "core/physics/contact_law.h"
#include "core/physics/hd.h"

namespace sg {

enum class WallKind : int { Plane = 0, Rectangle = 1, Disc = 2, Cylinder = 3 };

template <class Real>
struct Wall {
  WallKind kind = WallKind::Plane;
  Vec3<Real> origin{0, 0, 0};  // a point of the plane / centre of the rectangle, m
  Vec3<Real> normal{0, 0, 1};  // unit normal (plane: into the domain), dimensionless
  Vec3<Real> axis_u{1, 0, 0};  // rectangle only: first in-plane unit axis
  Vec3<Real> axis_v{0, 1, 0};  // rectangle only: second in-plane unit axis
  Real half_u = 0;             // rectangle half extent along u; disc and cylinder radius, m
  Real half_v = 0;             // rectangle half extent along v, m
  Real slot_half_width = 0;    // half width of the rectangle's slot / radius of the disc's hole, m (0: none)
  bool slot_open = false;      // the slot is a hole only while open
  int material = 0;            // index into the scene's materials
};

// Closest point of the rectangle (with its slot, when open) to p.
template <class Real>
SG_HD Vec3<Real> rectangle_closest_point(const Wall<Real>& w, const Vec3<Real>& p) {
  const Vec3<Real> rel = p - w.origin;
  Real a = glm::dot(rel, w.axis_u);
  Real b = glm::dot(rel, w.axis_v);
  a = a < -w.half_u ? -w.half_u : (a > w.half_u ? w.half_u : a);
  b = b < -w.half_v ? -w.half_v : (b > w.half_v ? w.half_v : b);
  if (w.slot_open && w.slot_half_width > Real(0)) {
    // Inside the hole: the nearest solid material is the slot edge on the grain's side.
    if (a > -w.slot_half_width && a < w.slot_half_width) a = a < Real(0) ? -w.slot_half_width : w.slot_half_width;
  }
  return w.origin + a * w.axis_u + b * w.axis_v;
}

// Closest point of the disc (an annulus while its hole is open) to p.
template <class Real>
SG_HD Vec3<Real> disc_closest_point(const Wall<Real>& w, const Vec3<Real>& p) {
  const Vec3<Real> rel = p - w.origin;
  Vec3<Real> q = rel - glm::dot(rel, w.normal) * w.normal;  // in-plane offset from the centre
  const Real rho = sqrt(glm::dot(q, q));
  Real target = rho > w.half_u ? w.half_u : rho;
  if (w.slot_open && w.slot_half_width > Real(0) && target < w.slot_half_width) target = w.slot_half_width;
  if (rho > Real(0)) q *= target / rho;
  else q = target * w.axis_u;  // on the axis: any radial direction is as close
  return w.origin + q;
}

// Contact of a grain (centre x, velocity v, spin omega, radius r, mass m) with a wall. Returns false
// when they do not touch. kSpin = false: the grain does not spin; omega is not read.
template <class Real, bool kSpin = true>
SG_HD bool grain_wall_contact(const Wall<Real>& w, const Vec3<Real>& x, const Vec3<Real>& v, const Vec3<Real>& omega,
                              Real r, Real m, ContactPoint<Real>& out) {
  Vec3<Real> n;
  Real dist;
  if (w.kind == WallKind::Plane) {
    dist = glm::dot(x - w.origin, w.normal);
    if (dist >= r) return false;
    n = w.normal;
  } else if (w.kind == WallKind::Cylinder) {
    const Vec3<Real> rel = x - w.origin;
    const Vec3<Real> radial = rel - glm::dot(rel, w.normal) * w.normal;
    const Real rho = sqrt(glm::dot(radial, radial));
    dist = w.half_u - rho;  // distance from the centre to the wall, inwards
    if (dist >= r) return false;
    n = rho > Real(0) ? -radial / rho : w.axis_u;
  } else {
    const Vec3<Real> d = x - (w.kind == WallKind::Disc ? disc_closest_point(w, x) : rectangle_closest_point(w, x));
    const Real dist2 = glm::dot(d, d);
    if (dist2 >= r * r) return false;
    dist = sqrt(dist2);
    if (dist > Real(0)) {
      n = d * (Real(1) / dist);
    } else {
      n = w.normal;  // centre exactly in the plate: push along the plate normal
    }
  }
  out.normal = n;
  out.overlap = r - dist;
  // The wall is at rest, so the relative velocity is the grain's surface velocity at the contact.
  if constexpr (kSpin) out.relative_velocity = v + glm::cross(omega, -r * n);
  else out.relative_velocity = v;
  out.effective_radius = r;
  out.effective_mass = m;
  out.lever_arm = r;
  return true;
}

}  // namespace sg
