// The per-grain arrays of a backend as the shared step routines see them: plain pointers, host or
// device memory, in the backend's precision. The CPU backend points them at its vectors, the CUDA
// backend at its device rows; the routines of core/backend/grain_*.h and core/neighbor/neighbor_build.h
// read and write a grain through them, so that the OpenMP loops and the kernels run one source.
#pragma once

#include <cstdint>

#include "core/physics/hd.h"

namespace sg {

template <class Real>
struct GrainArrays {
  int n = 0;                                                  // grains
  Real *x = nullptr, *y = nullptr, *z = nullptr;              // position of the centre, m              (n each)
  Real *vx = nullptr, *vy = nullptr, *vz = nullptr;           // velocity, m/s                          (n each)
  Real *wx = nullptr, *wy = nullptr, *wz = nullptr;           // angular velocity, rad/s                (n each)
  Real *fx = nullptr, *fy = nullptr, *fz = nullptr;           // force incl. gravity at the last evaluation, N  (n each)
  Real *tx = nullptr, *ty = nullptr, *tz = nullptr;           // contact torque at the last evaluation, N m     (n each)
  Real *radius = nullptr, *mass = nullptr;                    // m, kg                                  (n each)
  std::int32_t* material = nullptr;                           // index into the scene's materials       (n)
  std::int32_t* id = nullptr;                                 // stable grain id                        (n)
  std::int32_t* contacts = nullptr;                           // contacts at the last force evaluation  (n)
  Real *x_ref = nullptr, *y_ref = nullptr, *z_ref = nullptr;  // positions at the last neighbour rebuild, m  (n each)
  std::uint8_t* reset = nullptr;  // 1: drop this grain's contact history at the next rebuild (teleported)  (n)
};

// Grains [first, first + count) of `g`, numbered from 0: one replica's slice of a backend's arrays.
template <class Real>
SG_HD GrainArrays<Real> slice_of(GrainArrays<Real> g, int first, int count) {
  g.n = count;
  Real** reals[] = {&g.x,  &g.y,  &g.z,  &g.vx, &g.vy, &g.vz,     &g.wx,   &g.wy,    &g.wz,    &g.fx,
                    &g.fy, &g.fz, &g.tx, &g.ty, &g.tz, &g.radius, &g.mass, &g.x_ref, &g.y_ref, &g.z_ref};
  for (Real** r : reals)
    if (*r) *r += first;
  std::int32_t** ints[] = {&g.material, &g.id, &g.contacts};
  for (std::int32_t** a : ints)
    if (*a) *a += first;
  if (g.reset) g.reset += first;
  return g;
}

// A grain's vectors as a step variant sees them. In a plane (kPlanar) y and v_y are 0 and the spin is
// about y alone: those components are not read, and only differences of positions enter the
// grain–grain geometry, which are exactly 0 in y. Without spin (kSpin = false) no spin is read.
template <bool kPlanar, class Real>
SG_HD Vec3<Real> position_of(const GrainArrays<Real>& g, int i) {
  return {g.x[i], kPlanar ? Real(0) : g.y[i], g.z[i]};
}
template <bool kPlanar, class Real>
SG_HD Vec3<Real> velocity_of(const GrainArrays<Real>& g, int i) {
  return {g.vx[i], kPlanar ? Real(0) : g.vy[i], g.vz[i]};
}
template <bool kSpin, bool kPlanar, class Real>
SG_HD Vec3<Real> spin_of(const GrainArrays<Real>& g, int i) {
  if constexpr (!kSpin) return {0, 0, 0};
  else if constexpr (kPlanar) return {0, g.wy[i], 0};
  else return {g.wx[i], g.wy[i], g.wz[i]};
}

}  // namespace sg
