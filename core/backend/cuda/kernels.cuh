// Device data layouts and the drivers of the CUDA kernels. Kernels take small structs of device
// pointers; the drivers launch them on a stream. Real is float or double.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "core/backend/cuda/cuda_check.cuh"
#include "core/physics/material.h"
#include "core/physics/wall.h"

namespace sg::cuda {

// Particle arrays on the device (structure of arrays), n grains.
template <class Real>
struct Grains {
  int n = 0;
  Real *x, *y, *z;      // position, m
  Real *vx, *vy, *vz;   // velocity, m/s
  Real *wx, *wy, *wz;   // angular velocity, rad/s
  Real *fx, *fy, *fz;   // force incl. gravity at the last evaluation, N
  Real *tx, *ty, *tz;   // torque, N m
  Real *radius, *mass;  // m, kg
  std::int32_t *material, *id, *contacts;
  Real *x_ref, *y_ref, *z_ref;  // positions at the last neighbour rebuild, m
  std::uint8_t* reset;          // 1: drop this grain's history at the next rebuild
};

// Verlet list, column-major so that a warp reads consecutive grains: entry k of grain i is at k * n + i.
template <class Real>
struct Neighbors {
  int capacity = 0;          // entries per grain
  std::int32_t* count;       // partners of each grain (may exceed capacity: overflow)    (n)
  std::int32_t* partner;     // partner index                                          (capacity x n)
  std::int32_t* partner_id;  // partner stable id, to carry springs across rebuilds    (capacity x n)
  Vec3<Real>* spring;        // tangential spring, m                                   (capacity x n)
};

// Everything the force kernel reads besides the grains and the list.
template <class Real>
struct ForceParams {
  Vec3<Real> gravity;
  Real dt;
  bool clamp_normal;
  int n_materials;
  const PairMaterial<Real>* grain_pairs;  // [mi * n_materials + mj]
  int n_walls;
  const Wall<Real>* walls;
  const PairMaterial<Real>* wall_pairs;   // [mi * n_walls + w]
  Vec3<Real>* wall_spring;                // [w * n + i]
  bool frictionless;                      // μ = 0 everywhere: launch the normal-force-only kernel
};

// ---- step kernels (step_kernels.cu) --------------------------------------------------------------
// v += kick_dt F/m, ω += kick_dt T/I; then, if drift_dt > 0, x += drift_dt v and raise *need_rebuild
// when a grain has moved more than half the skin since the last rebuild.
template <class Real>
void launch_kick_drift(const Grains<Real>& g, Real kick_dt, Real drift_dt, Real half_skin,
                       int* need_rebuild, cudaStream_t s);
template <class Real>
void launch_forces(const Grains<Real>& g, const Neighbors<Real>& nb, const ForceParams<Real>& p, cudaStream_t s);

// ---- neighbour search (neighbor_kernels.cu) --------------------------------------------------------
struct CellGridGeometry {
  float origin[3];  // lower corner, m
  float cell_size;  // m
  int dims[3];
};
// Bounding box of the positions: lo, hi written to out[0..2], out[3..5] (device), using temp storage.
template <class Real>
void launch_bounds(const Grains<Real>& g, Real* out, void* temp, std::size_t& temp_bytes, cudaStream_t s);
template <class Real>
void launch_cell_keys(const Grains<Real>& g, CellGridGeometry grid, std::uint32_t* keys, std::int32_t* order,
                      cudaStream_t s);
void sort_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in, std::int32_t* order_out,
                  int n, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s);
void launch_cell_ranges(const std::uint32_t* sorted_keys, int n, std::int32_t* cell_start, std::int32_t* cell_end,
                        cudaStream_t s);
// Build the new list from grains already in cell order; springs are copied from `old` (rows in the same
// order) by partner id. *overflow gets the largest partner count when it exceeds the capacity.
// `order[i]` is the index grain i had when `old` was built (old_n grains then); null: no old list.
template <class Real>
void launch_build_list(const Grains<Real>& g, CellGridGeometry grid, const std::int32_t* cell_start,
                       const std::int32_t* cell_end, Real skin, const Neighbors<Real>& old, int old_n,
                       const std::int32_t* order, const Neighbors<Real>& out, int* max_count, cudaStream_t s);
// out[i] = in[order[i]] for `rows` rows of n (column-major rows: row r at r * n).
template <class T>
void launch_gather(const T* in, T* out, const std::int32_t* order, int n, int rows, cudaStream_t s);

}  // namespace sg::cuda

namespace sg::cuda {
// Indices of the grains with z < z_cut, appended at *count (any order).
template <class Real>
void launch_find_below(const Grains<Real>& g, Real z_cut, std::int32_t* index, int* count, cudaStream_t s);
// Put grains idx[0..k) at rest at (px, py, pz), feeling only gravity, history to be dropped.
template <class Real>
void launch_relocate(const Grains<Real>& g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                     Vec3<Real>* wall_spring, int n_walls, cudaStream_t s);
}  // namespace sg::cuda
