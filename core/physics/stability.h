// Per-grain stability checks, written once for the CPU loops and the CUDA kernels (SG_HD).
//
// A run that is pushed too far (dt too large, grains fired too fast, an exploding packing) shows it
// first in single grains: a NaN or Inf in the state, a grain far outside the domain, a speed no fall
// through the domain can give, or an overlap with a wall or a neighbour far beyond what Hertz contacts
// of resolved collisions reach. Each check below looks at one grain (and one wall or neighbour) and
// returns a verdict; a backend runs them over every grain and keeps the first failing grain (lowest
// index, checks in the order of HealthIssue). The system-level check (energy growing without a
// source) is done by the driver from the sums the backend returns (core/sim/health_monitor.h).
#pragma once

#include "core/physics/hd.h"
#include "core/physics/wall.h"

namespace sg {

// What was exceeded, in the order a grain is checked. Values are stable (the CUDA side stores them).
enum class HealthIssue : int {
  None = 0,
  NonFinite = 1,      // a position, velocity or spin component is NaN or ±Inf
  OutsideDomain = 2,  // the centre left the scene's bounding box (with its margin); value = distance out, m
  TooFast = 3,        // |v| beyond the fastest fall the domain allows; value = |v|, m/s
  InsideWall = 4,     // the centre crossed a one-sided wall (plane, cylinder); value = depth past it, m
  WallOverlap = 5,    // grain–wall overlap / radius beyond the limit
  GrainOverlap = 6,   // grain–grain overlap / smaller radius beyond the limit
  EnergyGrowth = 7,   // system level: E_kin + E_pot(gravity) above the energy budget
};

template <class Real>
struct GrainVerdict {
  HealthIssue issue = HealthIssue::None;
  Real value = 0;  // what was measured (unit per issue above)
  Real limit = 0;  // what it was allowed to be
  int other = -1;  // the wall index (wall checks) or the partner grain's index (pair check)
  SG_HD bool ok() const { return issue == HealthIssue::None; }
};

// True when a is neither NaN nor ±Inf. (a − a is 0 for finite a and NaN otherwise; the build does not
// use -ffast-math, which would fold it.)
template <class Real>
SG_HD bool finite_value(Real a) {
  return (a - a) == Real(0);
}

// The checks of one grain on its own: finite state, inside the box [lo, hi], speed at most max_speed.
template <class Real>
SG_HD GrainVerdict<Real> check_grain_alone(const Vec3<Real>& x, const Vec3<Real>& v, const Vec3<Real>& w,
                                           const Vec3<Real>& lo, const Vec3<Real>& hi, Real max_speed) {
  GrainVerdict<Real> out;
  bool finite = true;
  for (int k = 0; k < 3; ++k) finite = finite && finite_value(x[k]) && finite_value(v[k]) && finite_value(w[k]);
  if (!finite) {
    out.issue = HealthIssue::NonFinite;
    return out;
  }
  Real outside = 0;  // largest distance beyond a face of the box, m
  for (int k = 0; k < 3; ++k) {
    const Real below = lo[k] - x[k], above = x[k] - hi[k];
    outside = below > outside ? below : outside;
    outside = above > outside ? above : outside;
  }
  if (outside > Real(0)) {
    out.issue = HealthIssue::OutsideDomain, out.value = outside, out.limit = 0;
    return out;
  }
  const Real speed = sqrt(glm::dot(v, v));
  if (speed > max_speed) out.issue = HealthIssue::TooFast, out.value = speed, out.limit = max_speed;
  return out;
}

// Grain (centre x, radius r) against one wall: inside a one-sided wall, or an overlap beyond
// max_overlap_fraction × r. `wall_index` is recorded in the verdict.
template <class Real>
SG_HD GrainVerdict<Real> check_grain_wall(const Wall<Real>& wall, int wall_index, const Vec3<Real>& x, Real r,
                                          Real max_overlap_fraction) {
  GrainVerdict<Real> out;
  ContactPoint<Real> c;
  const Vec3<Real> zero{0, 0, 0};
  if (!grain_wall_contact(wall, x, zero, zero, r, Real(1), c)) return out;
  out.other = wall_index;
  const bool one_sided = wall.kind == WallKind::Plane || wall.kind == WallKind::Cylinder;
  if (one_sided && c.overlap > r) {
    out.issue = HealthIssue::InsideWall, out.value = c.overlap - r, out.limit = 0;
  } else if (c.overlap > max_overlap_fraction * r) {
    out.issue = HealthIssue::WallOverlap, out.value = c.overlap / r, out.limit = max_overlap_fraction;
  }
  return out;
}

// Grain i against its neighbour j: overlap / min(r_i, r_j) beyond max_overlap_fraction.
template <class Real>
SG_HD GrainVerdict<Real> check_grain_pair(const Vec3<Real>& xi, Real ri, const Vec3<Real>& xj, Real rj, int j,
                                          Real max_overlap_fraction) {
  GrainVerdict<Real> out;
  const Vec3<Real> d = xi - xj;
  const Real reach = ri + rj;
  const Real dist2 = glm::dot(d, d);
  if (dist2 >= reach * reach) return out;
  const Real rmin = ri < rj ? ri : rj;
  const Real fraction = (reach - sqrt(dist2)) / rmin;
  if (fraction > max_overlap_fraction)
    out.issue = HealthIssue::GrainOverlap, out.value = fraction, out.limit = max_overlap_fraction, out.other = j;
  return out;
}

// Every check of grain i in the order of HealthIssue; the first that fails. A wall crossing is worse
// than an overlap, so all walls are looked at and the worse kept. `partner(k, xj, rj, j)` gives the
// k-th of `partners` neighbours (its centre, radius and index).
template <class Real, class Partner>
SG_HD GrainVerdict<Real> check_grain(const Vec3<Real>& x, const Vec3<Real>& v, const Vec3<Real>& w, Real r,
                                     const Vec3<Real>& lo, const Vec3<Real>& hi, Real max_speed,
                                     const Wall<Real>* walls, int n_walls, Real max_overlap_fraction, int partners,
                                     Partner&& partner) {
  GrainVerdict<Real> out = check_grain_alone(x, v, w, lo, hi, max_speed);
  if (!out.ok()) return out;
  GrainVerdict<Real> wall_verdict;
  for (int k = 0; k < n_walls; ++k) {
    const GrainVerdict<Real> c = check_grain_wall(walls[k], k, x, r, max_overlap_fraction);
    if (!c.ok() && (wall_verdict.ok() || c.issue < wall_verdict.issue)) wall_verdict = c;
  }
  if (!wall_verdict.ok()) return wall_verdict;
  for (int k = 0; k < partners; ++k) {
    Vec3<Real> xj;
    Real rj;
    int j;
    partner(k, xj, rj, j);
    out = check_grain_pair(x, r, xj, rj, j, max_overlap_fraction);
    if (!out.ok()) return out;
  }
  return out;
}

}  // namespace sg
