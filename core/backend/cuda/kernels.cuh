// Device data layouts and the drivers of the CUDA kernels. Kernels take small structs of device
// pointers; the drivers launch them on a stream. Real is float or double.
#pragma once

#include <cuda_runtime.h>

#include <cstdint>

#include "core/backend/cuda/cuda_check.cuh"
#include "core/backend/grain_forces.h"
#include "core/backend/step_variant.h"
#include "core/neighbor/neighbor_build.h"
#include "core/physics/material.h"
#include "core/physics/wall.h"
#include "core/state/grain_arrays.h"

namespace sg::cuda {

// Particle arrays on the device (structure of arrays), n grains: the arrays the shared step routines
// take (core/state/grain_arrays.h), pointing at the backend's device rows.
template <class Real>
using Grains = GrainArrays<Real>;

// Verlet list, column-major so that a warp reads consecutive grains: entry k of grain i is at k * n + i.
template <class Real>
struct Neighbors {
  int capacity = 0;          // entries per grain
  std::int32_t* count;       // partners of each grain (may exceed capacity: overflow)    (n)
  std::int32_t* partner;     // partner index                                          (capacity x n)
  std::int32_t* partner_id;  // partner stable id, to carry springs across rebuilds    (capacity x n)
  Vec3<Real>* spring;        // tangential spring, m                                   (capacity x n)
};

// Row i of a column-major list with n grains, as the shared routines take it (at most `capacity`
// entries are stored; a count above it is an overflow).
template <class Real>
__host__ __device__ inline NeighborRow<Real> column_row(const Neighbors<Real>& nb, int n, int i) {
  const int count = nb.count[i] < nb.capacity ? nb.count[i] : nb.capacity;
  return {nb.partner + i, nb.partner_id + i, nb.spring + i, n, count};
}

// Everything the force kernel reads besides the grains and the list.
template <class Real>
struct ForceParams {
  GrainForceModel<Real> model;  // what grain_forces() reads: gravity, dt, pair tables, walls
  Vec3<Real>* wall_spring;      // [w * n + i]
  StepVariant variant;          // which forces kernel to launch
  // Inside a CUDA graph: when *poisoned is set (a list build overflowed) the kernel does nothing, so
  // that the host can finish the step with a larger list. Null outside graphs.
  const int* poisoned = nullptr;
};

// ---- step kernels (step_kernels.cu) --------------------------------------------------------------
// half_kicks (1 or 2) times v += half_dt F/m, ω += half_dt T/I (as `variant` says); then, if drift_dt > 0,
// x += drift_dt v and raise *need_rebuild when a grain has moved more than `trigger` (m; half the skin
// by default) since the last rebuild.
template <class Real>
void launch_kick_drift(const Grains<Real>& g, const StepVariant& variant, Real half_dt, int half_kicks, Real drift_dt,
                       Real trigger, int* need_rebuild, cudaStream_t s);
template <class Real>
void launch_forces(const Grains<Real>& g, const Neighbors<Real>& nb, const ForceParams<Real>& p, cudaStream_t s);

// ---- neighbour search (neighbor_kernels.cu) --------------------------------------------------------
// Bounding box of the positions: lo, hi written to out[0..2], out[3..5] (device), using temp storage.
template <class Real>
void launch_bounds(const Grains<Real>& g, Real* out, void* temp, std::size_t& temp_bytes, cudaStream_t s);
// Grid from the bounding box (device): grid_geometry() with cells no smaller than 2 r_max + skin. One
// thread; written to *grid on the device.
template <class Real>
void launch_grid_geometry(const Real* bounds, Real max_radius, Real skin, int n, GridGeometry* grid, cudaStream_t s);
template <class Real>
void launch_cell_keys(const Grains<Real>& g, const GridGeometry* grid, std::uint32_t* keys, std::int32_t* order,
                      cudaStream_t s);
void sort_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in, std::int32_t* order_out,
                  int n, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s);
void launch_cell_ranges(const std::uint32_t* sorted_keys, int n, std::int32_t* cell_start, std::int32_t* cell_end,
                        cudaStream_t s);
// Build the new list from grains already in cell order; springs are copied from `old` (rows in the same
// order) by partner id. *overflow gets the largest partner count when it exceeds the capacity.
// `order[i]` is the index grain i had when `old` was built (old_n grains then); null: no old list.
template <class Real>
void launch_build_list(const Grains<Real>& g, const GridGeometry* grid, const std::int32_t* cell_start,
                       const std::int32_t* cell_end, Real skin, const Neighbors<Real>& old, int old_n,
                       const std::int32_t* order, const Neighbors<Real>& out, int* max_count, cudaStream_t s);
// out[r * out_n + i] = in[r * in_n + order[i]] for i < out_n and `rows` rows (row r of an array of
// rows x n is at r * n).
template <class T>
void launch_gather(const T* in, int in_n, T* out, int out_n, const std::int32_t* order, int rows, cudaStream_t s);
inline constexpr int kNoCopy = 0, kCopyList = 1;
// Close a rebuild: if *max_count (the largest overflowing partner count) exceeds built.capacity, set
// *poisoned and change nothing else (the host grows the list and builds again). Otherwise, with
// copy = kCopyList, copy `built` into `list` (same capacity and n), and in any case store the reference
// positions, clear the reset flags and *need_rebuild, and count the rebuild.
template <class Real>
void launch_finish_rebuild(const Grains<Real>& g, const Neighbors<Real>& built, const Neighbors<Real>& list, int copy,
                           const int* max_count, int* poisoned, int* need_rebuild, unsigned* rebuilds, cudaStream_t s);

}  // namespace sg::cuda

namespace sg::cuda {
// Indices of the grains with z < z_cut, appended at *count (any order).
template <class Real>
void launch_find_below(const Grains<Real>& g, Real z_cut, std::int32_t* index, int* count, cudaStream_t s);
// Put grains idx[0..k) at rest at (px, py, pz), feeling only gravity, history to be dropped.
template <class Real>
void launch_relocate(const Grains<Real>& g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                     Vec3<Real>* wall_spring, int n_walls, cudaStream_t s);

// ---- step control inside a CUDA graph (step_graph_kernels.cu) ---------------------------------------
// Sets the IF condition of the rebuild to *need_rebuild.
void launch_decide_rebuild(const int* need_rebuild, cudaGraphConditionalHandle rebuild_if, cudaStream_t s);
// Ends one step of the WHILE loop: if *poisoned, stops the loop with *steps_left unchanged (the
// poisoned step is not done); else decrements *steps_left and continues while it is > 0.
void launch_step_end(unsigned long long* steps_left, const int* poisoned, cudaGraphConditionalHandle loop,
                     cudaStream_t s);
}  // namespace sg::cuda

#include "core/state/grain_instance.h"
#include "core/stats/grain_sample.h"

namespace sg::cuda {
// ---- sampling without a host copy of the state (sample_kernels.cu) ----------------------------------
// Render records of every grain into dst (device memory, e.g. a mapped OpenGL buffer).
template <class Real>
void launch_pack_instances(const Grains<Real>& g, GrainInstance* dst, Vec3<double> gravity, cudaStream_t s);
// Reductions over all grains, in a fixed order (the same bits every run): out[0] Σ ½mv², out[1] Σ ½Iω²,
// out[2] Σ contacts, out[3] grains with z > z_level. `partial` holds reduction_blocks(n) x 4 doubles.
int reduction_blocks(int n);
template <class Real>
void launch_totals(const Grains<Real>& g, double z_level, double* partial, double* out, cudaStream_t s);
// Indices of the grains with z + r >= min_top, appended at *count (any order).
template <class Real>
void launch_find_top(const Grains<Real>& g, double min_top, std::int32_t* index, int* count, cudaStream_t s);
// One field snapshot added to sums (cells x (kFieldSumsFixed + n_eps)) with double atomics.
template <class Real>
void launch_sample_fields(const Grains<Real>& g, FieldGridParams grid, Vec3<double> gravity, const double* eps,
                          int n_eps, double* sums, cudaStream_t s);
}  // namespace sg::cuda

namespace sg::cuda {
// ---- stability check (health_kernels.cu) ------------------------------------------------------------
struct HealthParams {
  Vec3<double> lo, hi;  // domain box incl. margin, m
  double max_speed;     // m/s
  double max_overlap_fraction;
  const Wall<double>* walls;  // device copy of the limits' walls
  int n_walls;
  Vec3<double> gravity;  // m/s²
};
struct HealthResult {
  double sums[4];    // Σ kinetic (incl. rotation), Σ −m g·x, Σ m, max v²
  int bad, fastest;  // indices (−1: none)
  int issue, other;  // HealthIssue of `bad`; wall index or partner id
  double value, limit;
  int id[2];  // stable ids of bad and fastest
  double position[2][3];
};
// The check of every grain; the result is written to *out (device). `partial` holds
// reduction_blocks(n) x 4 doubles, `keys` reduction_blocks(n) words; `first_bad` is one int of scratch.
template <class Real>
void launch_health(const Grains<Real>& g, const Neighbors<Real>& nb, const HealthParams& p, double* partial,
                   unsigned long long* keys, int* first_bad, HealthResult* out, cudaStream_t s);
}  // namespace sg::cuda
