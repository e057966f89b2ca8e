// What one grain contributes to the run's samples, written once as SG_HD functions so that the host
// accumulators (FieldAccumulator::add, Simulation's time-series row) and the CUDA backend's sampling
// kernels compute the same thing from the same formulas.
#pragma once

#include <cmath>

#include "core/physics/hd.h"
#include "core/physics/sphere.h"

namespace sg {

// The x–z (or r–z) grid of the fields, as plain values a kernel can take.
struct FieldGridParams {
  int axisymmetric = 0;   // 1: r–z grid about the z axis (silo)
  double u0 = 0, z0 = 0;  // lower corner (x or r, and z), m
  double cell = 0;        // cell edge, m
  int nu = 0, nz = 0;     // cells along u and z
};

// Per-cell sums, in this order, then one free-fall count per ε: the layout of FieldAccumulator's sums
// and of the device's.
enum FieldSum { kSumGrains, kSumVu, kSumVz, kSumSpeed, kSumVolume, kSumContacts, kSumNoContact, kFieldSumsFixed };

// One grain of the given state; every quantity in SI units. F includes gravity, so a contact-free
// grain has a = F/m = g and deviation 0.
struct GrainSample {
  double x, y, z, vx, vy, vz, fx, fy, fz, mass, radius;
  int contacts;
};

// The cell of a grain centre (k * nu + i), or −1 outside the grid; *vu gets the grain's velocity
// along u (radial for r–z grids).
SG_HD int field_cell(const FieldGridParams& g, const GrainSample& s, double* vu) {
  const double u = g.axisymmetric ? sqrt(s.x * s.x + s.y * s.y) : s.x;
  const int i = static_cast<int>(floor((u - g.u0) / g.cell));
  const int k = static_cast<int>(floor((s.z - g.z0) / g.cell));
  if (i < 0 || i >= g.nu || k < 0 || k >= g.nz) return -1;
  *vu = g.axisymmetric ? (u > 0 ? (s.x * s.vx + s.y * s.vy) / u : 0.0) : s.vx;
  return k * g.nu + i;
}

// |a − g| / |g|: the free-fall test is free_fall_deviation < ε. gravity_norm > 0.
SG_HD double free_fall_deviation(const GrainSample& s, const Vec3<double>& gravity, double gravity_norm) {
  const Vec3<double> d = Vec3<double>{s.fx, s.fy, s.fz} / s.mass - gravity;
  return sqrt(glm::dot(d, d)) / gravity_norm;
}

// The fixed sums of one grain (kFieldSumsFixed values, FieldSum order).
SG_HD void field_sums_of(const GrainSample& s, double vu, double* out) {
  out[kSumGrains] = 1;
  out[kSumVu] = vu;
  out[kSumVz] = s.vz;
  out[kSumSpeed] = sqrt(s.vx * s.vx + s.vy * s.vy + s.vz * s.vz);
  out[kSumVolume] = sphere_volume(s.radius);
  out[kSumContacts] = s.contacts;
  out[kSumNoContact] = s.contacts == 0 ? 1.0 : 0.0;
}

}  // namespace sg
