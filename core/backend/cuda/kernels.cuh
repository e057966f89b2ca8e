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

// ---- replicas ------------------------------------------------------------------------------------
// One replica's own parameters (replicas of one scene differ in their grains and walls).
template <class Real>
struct ReplicaPart {
  Real skin = 0;        // absolute Verlet skin, m
  Real trigger2 = 0;    // (rebuild trigger)², m²: a grain that moved farther since the last rebuild rebuilds
  Real max_radius = 0;  // the replica's largest grain radius, m (its grid's cells are ≥ 2 r_max + skin)
  Real plane_y = 0;     // a 2D scene's plane (every grain's y), m
};

// The replicas as the kernels see them: replica r holds grains [first[r], first[r + 1]), contiguous
// after every reorder (the cell sort's keys number replica r's cells after replica r − 1's). One
// replica: the backend of one scene.
template <class Real>
struct Replicas {
  int count = 1;
  const std::int32_t* of = nullptr;         // replica of each grain (a row of the backend's ints)  (n)
  const std::int32_t* first = nullptr;      // first grain of each replica; first[count] = n        (count + 1)
  const ReplicaPart<Real>* part = nullptr;  //                                                      (count)
  // 1: the replica's list is rebuilt at the next rebuild (a grain passed its trigger, a command); the
  // others keep their rows, grain order and reference positions.                                  (count)
  int* rebuild = nullptr;
  // New − old index of each replica's grains since the list was built (a removal; else 0): the
  // partner indices of a kept row move by it.                                                     (count)
  const std::int32_t* shift = nullptr;
};

// The reductions' fixed-order chunks (core/backend/replica_layout.h's ReductionChunks on the device):
// chunk c is grains [begin[c], begin[c + 1]), at most kReductionChunk of them, all of segment
// segment[c]; segment s has chunks [first_chunk[s], first_chunk[s + 1]). One segment per replica, or
// one over all grains. Block c of a reduction sums chunk c; one block of a lone segment is what the
// block of a plain reduction over its grains would be, so the sums have the same bits.
inline constexpr int kReductionChunk = 256;
struct Segments {
  int count = 0;                              // segments
  int chunks = 0;                             // chunks in all
  const std::int32_t* begin = nullptr;        // (chunks + 1)
  const std::int32_t* segment = nullptr;      // (chunks)
  const std::int32_t* first_chunk = nullptr;  // (count + 1)
};

// Everything the force kernel reads besides the grains and the list.
template <class Real>
struct ForceParams {
  // What grain_forces() reads: gravity, dt, pair tables, and replica 0's walls and wall pairs; replica
  // r's are model.n_walls (walls) and n_materials x n_walls (wall pairs) further, its plane in
  // replicas.part[r].
  GrainForceModel<Real> model;
  Replicas<Real> replicas;
  Vec3<Real>* wall_spring;  // [w * n + i]
  StepVariant variant;      // which forces kernel to launch
  // Inside a CUDA graph: when *poisoned is set (a list build overflowed) the kernel does nothing, so
  // that the host can finish the step with a larger list. Null outside graphs.
  const int* poisoned = nullptr;
};

// ---- step kernels (step_kernels.cu) --------------------------------------------------------------
// half_kicks (1 or 2) times v += half_dt F/m, ω += half_dt T/I (as `variant` says); then, if drift_dt > 0,
// x += drift_dt v, and a grain that has moved more than its replica's trigger (half the skin by default)
// since the replica's last rebuild raises the replica's rebuild flag and *need_rebuild.
template <class Real>
void launch_kick_drift(const Grains<Real>& g, const StepVariant& variant, Real half_dt, int half_kicks, Real drift_dt,
                       const Replicas<Real>& rep, int* need_rebuild, cudaStream_t s);
template <class Real>
void launch_forces(const Grains<Real>& g, const Neighbors<Real>& nb, const ForceParams<Real>& p, cudaStream_t s);

// ---- neighbour search (neighbor_kernels.cu) --------------------------------------------------------
// Every replica's rebuild flag raised (SANDGLASS_CUDA_REBUILD=all: all replicas rebuild when one must).
void launch_flag_all(int* rebuild, int count, cudaStream_t s);
// Bounding box of each replica whose rebuild flag is raised, over the chunks of `chunks` (one segment
// per replica): bounds[k * count + r] for k = 0..2 the lowest x, y, z and k = 3..5 the highest, as
// ordered keys of the doubles (ordered_key), for atomicMin/atomicMax. The rows are reset first.
template <class Real>
void launch_bounds(const Grains<Real>& g, const Segments& chunks, const Replicas<Real>& rep, unsigned long long* bounds,
                   cudaStream_t s);
// Each flagged replica's grid from its bounding box: grid_geometry() of its grains with cells no
// smaller than 2 r_max + skin; a replica that is not rebuilt gets one cell. Their cells are numbered
// one replica after another (GridGeometry::first_cell), at most replica_cell_cap() in all. One block.
template <class Real>
void launch_grid_geometry(const unsigned long long* bounds, const Replicas<Real>& rep, GridGeometry* grids,
                          cudaStream_t s);
// The sort key of each grain, its cell in its replica's grid (the replica's one cell when it is not
// rebuilt, so that the stable sort keeps its grains in place), and order[i] = i.
template <class Real>
void launch_cell_keys(const Grains<Real>& g, const GridGeometry* grids, const Replicas<Real>& rep, std::uint32_t* keys,
                      std::int32_t* order, cudaStream_t s);
void sort_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in, std::int32_t* order_out,
                  int n, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s);
// The same for the flagged replicas alone (the default; SANDGLASS_CUDA_SORT=global sorts all grains
// with sort_by_cell instead): each replica's grains sorted on their own by their cell in its grid
// less its first cell (local keys: fewer bits), CUB's
// stable segmented radix sort over segment [begin[r], end[r]) of each flagged replica and none of the
// others, whose sorted keys (0) and order (i) the key kernel writes itself. The permutation is that of
// the global stable sort, with a sort's work for the flagged grains only.
template <class Real>
void launch_local_cell_keys(const Grains<Real>& g, const GridGeometry* grids, const Replicas<Real>& rep,
                            std::uint32_t* keys, std::int32_t* order, std::uint32_t* keys_sorted,
                            std::int32_t* order_sorted, int* segment_begin, int* segment_end, cudaStream_t s);
void sort_flagged_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in,
                          std::int32_t* order_out, int n, int segments, const int* segment_begin,
                          const int* segment_end, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s);
// The first and end slot of each cell of the sorted keys; with `grids` and `replica_of`, the keys are
// local (the replica's first cell is added).
void launch_cell_ranges(const std::uint32_t* sorted_keys, int n, std::int32_t* cell_start, std::int32_t* cell_end,
                        const GridGeometry* grids, const std::int32_t* replica_of, cudaStream_t s);
// Build the rows of the flagged replicas' grains, already in cell order, into `out`, on their replica's
// grid; springs are copied from `old` by partner id. *max_count gets the largest partner count when it
// exceeds the capacity. `order[i]` is the row grain i had in `old` (old_n grains then); null: no old
// list (every replica is flagged). With keep_rows, the rows of the other replicas are copied from `old`
// into `out` (their partners shifted by the replica's shift): `out` replaces the list; without, they
// are left alone (the built rows are copied into the list).
template <class Real>
void launch_build_list(const Grains<Real>& g, const GridGeometry* grids, const std::int32_t* cell_start,
                       const std::int32_t* cell_end, const Replicas<Real>& rep, const Neighbors<Real>& old, int old_n,
                       const std::int32_t* order, bool keep_rows, const Neighbors<Real>& out, int* max_count,
                       cudaStream_t s);
// out[r * out_n + i] = in[r * in_n + order[i]] for i < out_n and `rows` rows (row r of an array of
// rows x n is at r * n).
template <class T>
void launch_gather(const T* in, int in_n, T* out, int out_n, const std::int32_t* order, int rows, cudaStream_t s);
// The per-grain buffers that a rebuild reorders, each rows x n, with a scratch buffer of its size.
template <class T>
struct ReorderRows {
  T* buf;
  T* scratch;
  int rows;
};
template <class Real>
struct ReorderBuffers {
  ReorderRows<Real> reals;
  ReorderRows<std::int32_t> ints;
  ReorderRows<std::uint8_t> bytes;
  ReorderRows<Vec3<Real>> springs;
};
// The reorder of a rebuild in place, every buffer in one pair of launches: buf[r * n + i] =
// buf[r * n + order[i]] for the grains of flagged replicas (through the scratch buffers; a flagged
// replica's order stays within it), so that the buffers keep their addresses and the grains of the
// other replicas are not touched.
template <class Real>
void launch_reorder_flagged(const ReorderBuffers<Real>& b, int n, const std::int32_t* order, const Replicas<Real>& rep,
                            cudaStream_t s);
inline constexpr int kNoCopy = 0, kCopyList = 1;
// Close a rebuild: if *max_count (the largest overflowing partner count) exceeds built.capacity, set
// *poisoned and change nothing else (the host grows the list and builds again). Otherwise, for the
// grains of flagged replicas: with copy = kCopyList, copy their rows of `built` into `list` (same
// capacity and n); store their reference positions and clear their reset flags. Then lower the flags
// and *need_rebuild, and count one rebuild per flagged replica.
template <class Real>
void launch_finish_rebuild(const Grains<Real>& g, const Neighbors<Real>& built, const Neighbors<Real>& list, int copy,
                           const Replicas<Real>& rep, const int* max_count, int* poisoned, int* need_rebuild,
                           unsigned* rebuilds, cudaStream_t s);

}  // namespace sg::cuda

namespace sg::cuda {
// Selections in ascending order of index: flags[i] = 1 for a grain with z < z_cut (flag_below) or
// z + r >= min_top (flag_top), iota[i] = i; then select_flagged() compacts the flagged indices into out
// (CUB's order-keeping selection) and writes their number at *count. temp == nullptr: temp_bytes is set
// to what it needs.
template <class Real>
void launch_flag_below(const Grains<Real>& g, Real z_cut, std::uint8_t* flags, std::int32_t* iota, cudaStream_t s);
template <class Real>
void launch_flag_top(const Grains<Real>& g, double min_top, std::uint8_t* flags, std::int32_t* iota, cudaStream_t s);
void select_flagged(const std::int32_t* iota, const std::uint8_t* flags, std::int32_t* out, int* count, int n,
                    void* temp, std::size_t& temp_bytes, cudaStream_t s);
// Put grains idx[0..k) at rest at (px, py, pz), feeling only gravity, history to be dropped; their
// replicas' rebuild flags and *need_rebuild are raised.
template <class Real>
void launch_relocate(const Grains<Real>& g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                     Vec3<Real>* wall_spring, int n_walls, const Replicas<Real>& rep, int* need_rebuild,
                     cudaStream_t s);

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
// Reductions over each segment's grains, in a fixed order (the same bits every run): out[4 s + 0]
// Σ ½mv², [4 s + 1] Σ ½Iω², [4 s + 2] Σ contacts, [4 s + 3] grains with z > z_level[s] (device, one
// level per segment). `partial` holds max(chunks, 1) x 4 doubles.
template <class Real>
void launch_totals(const Grains<Real>& g, const Segments& seg, const double* z_level, double* partial, double* out,
                   cudaStream_t s);
// The field grids of a sample, one per replica (device arrays): replica r's cells are numbered from
// first_cell[r] in the concatenated sums.
struct FieldGrids {
  int replicas = 1;
  const FieldGridParams* grid = nullptr;      // (replicas)
  const std::uint32_t* first_cell = nullptr;  // (replicas)
  const std::int32_t* replica_of = nullptr;   // replica of each grain (Replicas::of)  (n)
};
// Scratch of a field sample (n grains each, temp: field_sort_temp_bytes(n)): the grains sorted by
// field cell, so that each cell sums its grains in a fixed order.
struct FieldSortBuffers {
  std::uint32_t *keys, *keys_sorted;
  std::int32_t *order, *order_sorted;
  void* temp;
  std::size_t temp_bytes;
};
// One field snapshot added to sums (cells, all replicas' together, x (kFieldSumsFixed + n_eps)): each
// cell's grains in a fixed order (sorted by cell, stable).
template <class Real>
void launch_sample_fields(const Grains<Real>& g, const FieldGrids& grids, int cells, Vec3<double> gravity,
                          const double* eps, int n_eps, double* sums, FieldSortBuffers sort, cudaStream_t s);
// The temporary storage the field sort needs for n grains, bytes.
std::size_t field_sort_temp_bytes(int n);
}  // namespace sg::cuda

namespace sg::cuda {
// ---- stability check (health_kernels.cu) ------------------------------------------------------------
// One segment's limits (a replica's, or those of all grains).
struct HealthParams {
  Vec3<double> lo, hi;  // domain box incl. margin, m
  double max_speed;     // m/s
  double max_overlap_fraction;
  const Wall<double>* walls;  // device copy of the limits' walls
  int n_walls;
  Vec3<double> gravity;  // m/s²
  int active = 1;        // 0: the segment is not checked (its result is empty)
};
struct HealthResult {
  double sums[4];    // Σ kinetic (incl. rotation), Σ −m g·x, Σ m, max v²
  int bad, fastest;  // indices (−1: none)
  int issue, other;  // HealthIssue of `bad`; wall index or partner id
  double value, limit;
  int id[2];  // stable ids of bad and fastest
  double position[2][3];
};
// The check of every grain of each active segment against the segment's params[s] (device, one per
// segment); segment s's result is written to out[s] (device). `partial` holds max(chunks, 1) x 4
// doubles, `keys` max(chunks, 1) words; `first_bad` is one int of scratch per segment.
template <class Real>
void launch_health(const Grains<Real>& g, const Neighbors<Real>& nb, const Segments& seg, const HealthParams* params,
                   double* partial, unsigned long long* keys, int* first_bad, HealthResult* out, cudaStream_t s);
}  // namespace sg::cuda
