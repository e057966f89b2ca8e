// Neighbour search on the device, for every replica in one launch each: per-replica bounding boxes
// (a fixed-chunk reduction with atomics on ordered keys), the replicas' grids numbered in one cell
// index space, cell keys, CUB radix sort by cell, cell ranges, and the Verlet list build that carries
// tangential springs over by partner id. Only replicas whose rebuild flag is raised are rebuilt; the
// others keep their grain order (one key for all their grains: the sort is stable) and their rows.
#include <cub/cub.cuh>

#include "core/backend/cuda/kernels.cuh"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
static_assert(kBlock == kReductionChunk, "the bounds kernel reduces one chunk per block");
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

__global__ void flag_all_kernel(int* rebuild, int count) {
  const int r = blockIdx.x * blockDim.x + threadIdx.x;
  if (r < count) rebuild[r] = 1;
}

// A double as an unsigned key that orders as the doubles do (−0 below +0, NaNs beyond ±∞), so that
// atomicMin/atomicMax of keys give the exact minimum and maximum, in any order. A float converts to
// double exactly and in order, so the float backend's bounds are its own values too.
__device__ unsigned long long ordered_key(double v) {
  const unsigned long long u = static_cast<unsigned long long>(__double_as_longlong(v));
  return (u >> 63) ? ~u : u | 0x8000000000000000ULL;
}
__device__ double from_ordered_key(unsigned long long k) {
  const unsigned long long u = (k >> 63) ? k & 0x7fffffffffffffffULL : ~k;
  return __longlong_as_double(static_cast<long long>(u));
}

// Block c: the lowest and highest x, y, z of chunk c, when its replica is rebuilt, folded into the
// replica's bounds with one atomic each (read 3 words a grain; MEM: 12 or 24 bytes).
template <class Real>
__global__ void bounds_kernel(Grains<Real> g, Segments chunks, Replicas<Real> rep, unsigned long long* bounds) {
  __shared__ unsigned long long key[6][kBlock / 32];
  const int c = blockIdx.x, t = threadIdx.x;
  if (c >= chunks.chunks) return;
  const int r = chunks.segment[c];
  if (!rep.rebuild[r]) return;  // the whole block: a chunk is one replica's
  const int i = chunks.begin[c] + t;
  const bool mine = i < chunks.begin[c + 1];
  unsigned long long k[6];
  const Real* axes[3] = {g.x, g.y, g.z};
  for (int a = 0; a < 3; ++a) {
    const unsigned long long v = mine ? ordered_key(double(axes[a][i])) : 0;
    k[a] = mine ? v : ~0ULL, k[3 + a] = v;
  }
  for (int offset = 16; offset > 0; offset /= 2)
    for (int q = 0; q < 6; ++q) {
      const unsigned long long o = __shfl_down_sync(0xffffffffu, k[q], offset);
      k[q] = q < 3 ? (o < k[q] ? o : k[q]) : (o > k[q] ? o : k[q]);
    }
  if (t % 32 == 0)
    for (int q = 0; q < 6; ++q) key[q][t / 32] = k[q];
  __syncthreads();
  if (t >= 6) return;
  unsigned long long best = key[t][0];
  for (int w = 1; w < kBlock / 32; ++w)
    best = t < 3 ? (key[t][w] < best ? key[t][w] : best) : (key[t][w] > best ? key[t][w] : best);
  unsigned long long* out = bounds + static_cast<std::size_t>(t) * rep.count + r;
  if (t < 3) atomicMin(out, best);
  else atomicMax(out, best);
}

// One block: each replica's grid (thread r, r + kBlock, …), then its first cell, the cells of the
// replicas before it (a block-wide exclusive scan, chunk by chunk).
template <class Real>
__global__ void grid_geometry_kernel(const unsigned long long* bounds, Replicas<Real> rep, GridGeometry* grids) {
  using Scan = cub::BlockScan<int, kBlock>;
  __shared__ typename Scan::TempStorage scan;
  int carry = 0;
  for (int base = 0; base < rep.count; base += kBlock) {
    const int r = base + threadIdx.x;
    GridGeometry grid;  // one cell: a replica that is not rebuilt
    if (r < rep.count && rep.rebuild[r]) {
      double lo[3], hi[3];
      for (int a = 0; a < 3; ++a)
        lo[a] = from_ordered_key(bounds[a * rep.count + r]), hi[a] = from_ordered_key(bounds[(3 + a) * rep.count + r]);
      const ReplicaPart<Real> part = rep.part[r];
      grid = grid_geometry(lo, hi, 2.0 * double(part.max_radius) + double(part.skin), rep.first[r + 1] - rep.first[r]);
    }
    int before = 0, all = 0;
    Scan(scan).ExclusiveSum(r < rep.count ? grid_cell_count(grid) : 0, before, all);
    grid.first_cell = carry + before;
    if (r < rep.count) grids[r] = grid;
    carry += all;
    __syncthreads();  // the scan's storage is used again
  }
}

template <class Real>
__global__ void cell_keys_kernel(Grains<Real> g, const GridGeometry* grids, Replicas<Real> rep, std::uint32_t* keys,
                                 std::int32_t* order) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const int r = rep.of[i];
  const GridGeometry& grid = grids[r];
  keys[i] = static_cast<std::uint32_t>(rep.rebuild[r] ? grid_cell_of(grid, g.x[i], g.y[i], g.z[i]) : grid.first_cell);
  order[i] = i;
}

template <class Real>
__global__ void local_cell_keys_kernel(Grains<Real> g, const GridGeometry* grids, Replicas<Real> rep,
                                       std::uint32_t* keys, std::int32_t* order, std::uint32_t* keys_sorted,
                                       std::int32_t* order_sorted, int* segment_begin, int* segment_end) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  for (int r = i; r < rep.count; r += gridDim.x * blockDim.x) {
    segment_begin[r] = rep.first[r];
    segment_end[r] = rep.rebuild[r] ? rep.first[r + 1] : rep.first[r];
  }
  if (i >= g.n) return;
  const int r = rep.of[i];
  if (rep.rebuild[r]) {
    const GridGeometry& grid = grids[r];
    keys[i] = static_cast<std::uint32_t>(grid_cell_of(grid, g.x[i], g.y[i], g.z[i]) - grid.first_cell);
    order[i] = i;
  } else {
    keys_sorted[i] = 0, order_sorted[i] = i;
  }
}

// A sorted grain's global cell: its key, plus its replica's first cell where the keys are local.
__device__ std::uint32_t global_cell(const std::uint32_t* keys, int i, const GridGeometry* grids,
                                     const std::int32_t* replica_of) {
  return keys[i] + (grids ? static_cast<std::uint32_t>(grids[replica_of[i]].first_cell) : 0u);
}

__global__ void cell_ranges_kernel(const std::uint32_t* keys, int n, std::int32_t* start, std::int32_t* end,
                                   const GridGeometry* grids, const std::int32_t* replica_of) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t k = global_cell(keys, i, grids, replica_of);
  if (i == 0 || global_cell(keys, i - 1, grids, replica_of) != k) start[k] = i;
  if (i == n - 1 || global_cell(keys, i + 1, grids, replica_of) != k) end[k] = i + 1;
}

// The cells of grains sorted by cell: slots [start, end) of a cell are the grains themselves (an empty
// cell has start −1).
struct SortedCells {
  const std::int32_t *cell_start, *cell_end;
  __device__ int begin(int c) const { return cell_start[c] < 0 ? 0 : cell_start[c]; }
  __device__ int end(int c) const { return cell_start[c] < 0 ? 0 : cell_end[c]; }
  __device__ int grain(int k) const { return k; }
};

// Grains are in cell order (key-sorted). `order[i]` is grain i's index in the old list's numbering.
// A grain of a rebuilt replica searches its replica's cells only (its grid's cells are its replica's:
// no grain of another replica is a candidate, whatever the coordinates).
template <class Real>
__global__ void build_list_kernel(Grains<Real> g, const GridGeometry* grids, const std::int32_t* start,
                                  const std::int32_t* end, Replicas<Real> rep, Neighbors<Real> old, int old_n,
                                  const std::int32_t* order, bool keep_rows, Neighbors<Real> out, int* max_count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const int r = rep.of[i];
  const int oi = order ? order[i] : -1;
  if (!rep.rebuild[r] && oi >= 0) {
    if (!keep_rows) return;
    // a kept row into the new list (MEM: 20 bytes per entry read and written)
    const NeighborRow<Real> from = column_row(old, old_n, oi);
    const int shift = rep.shift[r], room = from.count < out.capacity ? from.count : out.capacity;
    if (from.count > out.capacity) atomicMax(max_count, from.count);
    for (int k = 0; k < room; ++k) {
      const int e = k * old_n + oi, f = k * g.n + i;
      out.partner[f] = old.partner[e] + shift;
      out.partner_id[f] = old.partner_id[e];
      out.spring[f] = old.spring[e];
    }
    out.count[i] = from.count;
    return;
  }
  NeighborRow<Real> old_row;
  if (oi >= 0 && !g.reset[i]) old_row = column_row(old, old_n, oi);
  const NeighborRow<Real> out_row{out.partner + i, out.partner_id + i, out.spring + i, g.n, out.capacity};
  const int count = build_neighbor_row(g, grids[r], SortedCells{start, end}, i, rep.part[r].skin, old_row, out_row);
  out.count[i] = count;
  if (count > out.capacity) atomicMax(max_count, count);
}

}  // namespace

void launch_flag_all(int* rebuild, int count, cudaStream_t s) {
  flag_all_kernel<<<blocks_for(count), kBlock, 0, s>>>(rebuild, count);
  SG_CUDA_LAUNCHED("flag_all_kernel");
}

template <class Real>
void launch_bounds(const Grains<Real>& g, const Segments& chunks, const Replicas<Real>& rep, unsigned long long* bounds,
                   cudaStream_t s) {
  // The lows start at the highest key, the highs at the lowest.
  const std::size_t row = sizeof(unsigned long long) * rep.count;
  SG_CUDA(cudaMemsetAsync(bounds, 0xff, 3 * row, s));
  SG_CUDA(cudaMemsetAsync(bounds + 3 * static_cast<std::size_t>(rep.count), 0, 3 * row, s));
  if (chunks.chunks == 0) return;
  bounds_kernel<<<chunks.chunks, kBlock, 0, s>>>(g, chunks, rep, bounds);
  SG_CUDA_LAUNCHED("bounds_kernel");
}

template <class Real>
void launch_grid_geometry(const unsigned long long* bounds, const Replicas<Real>& rep, GridGeometry* grids,
                          cudaStream_t s) {
  grid_geometry_kernel<<<1, kBlock, 0, s>>>(bounds, rep, grids);
  SG_CUDA_LAUNCHED("grid_geometry_kernel");
}

template <class Real>
void launch_cell_keys(const Grains<Real>& g, const GridGeometry* grids, const Replicas<Real>& rep, std::uint32_t* keys,
                      std::int32_t* order, cudaStream_t s) {
  if (g.n == 0) return;
  cell_keys_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, grids, rep, keys, order);
  SG_CUDA_LAUNCHED("cell_keys_kernel");
}

void sort_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in, std::int32_t* order_out,
                  int n, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s) {
  SG_CUDA(cub::DeviceRadixSort::SortPairs(temp, temp_bytes, keys_in, keys_out, order_in, order_out, n, 0, key_bits, s));
}

template <class Real>
void launch_local_cell_keys(const Grains<Real>& g, const GridGeometry* grids, const Replicas<Real>& rep,
                            std::uint32_t* keys, std::int32_t* order, std::uint32_t* keys_sorted,
                            std::int32_t* order_sorted, int* segment_begin, int* segment_end, cudaStream_t s) {
  const int threads = g.n > rep.count ? g.n : rep.count;
  local_cell_keys_kernel<<<blocks_for(threads), kBlock, 0, s>>>(g, grids, rep, keys, order, keys_sorted, order_sorted,
                                                                segment_begin, segment_end);
  SG_CUDA_LAUNCHED("local_cell_keys_kernel");
}

void sort_flagged_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in,
                          std::int32_t* order_out, int n, int segments, const int* segment_begin,
                          const int* segment_end, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s) {
  SG_CUDA(cub::DeviceSegmentedRadixSort::SortPairs(temp, temp_bytes, keys_in, keys_out, order_in, order_out, n,
                                                   segments, segment_begin, segment_end, 0, key_bits, s));
}

void launch_cell_ranges(const std::uint32_t* sorted_keys, int n, std::int32_t* cell_start, std::int32_t* cell_end,
                        const GridGeometry* grids, const std::int32_t* replica_of, cudaStream_t s) {
  if (n == 0) return;
  cell_ranges_kernel<<<blocks_for(n), kBlock, 0, s>>>(sorted_keys, n, cell_start, cell_end, grids, replica_of);
  SG_CUDA_LAUNCHED("cell_ranges_kernel");
}

template <class Real>
void launch_build_list(const Grains<Real>& g, const GridGeometry* grids, const std::int32_t* cell_start,
                       const std::int32_t* cell_end, const Replicas<Real>& rep, const Neighbors<Real>& old, int old_n,
                       const std::int32_t* order, bool keep_rows, const Neighbors<Real>& out, int* max_count,
                       cudaStream_t s) {
  if (g.n == 0) return;
  build_list_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, grids, cell_start, cell_end, rep, old, old_n, order,
                                                       keep_rows, out, max_count);
  SG_CUDA_LAUNCHED("build_list_kernel");
}

#define SG_INSTANTIATE(R)                                                                                             \
  template void launch_bounds<R>(const Grains<R>&, const Segments&, const Replicas<R>&, unsigned long long*,          \
                                 cudaStream_t);                                                                       \
  template void launch_grid_geometry<R>(const unsigned long long*, const Replicas<R>&, GridGeometry*, cudaStream_t);  \
  template void launch_cell_keys<R>(const Grains<R>&, const GridGeometry*, const Replicas<R>&, std::uint32_t*,        \
                                    std::int32_t*, cudaStream_t);                                                     \
  template void launch_local_cell_keys<R>(const Grains<R>&, const GridGeometry*, const Replicas<R>&, std::uint32_t*,  \
                                          std::int32_t*, std::uint32_t*, std::int32_t*, int*, int*, cudaStream_t);    \
  template void launch_build_list<R>(const Grains<R>&, const GridGeometry*, const std::int32_t*, const std::int32_t*, \
                                     const Replicas<R>&, const Neighbors<R>&, int, const std::int32_t*, bool,         \
                                     const Neighbors<R>&, int*, cudaStream_t);
SG_INSTANTIATE(float)
SG_INSTANTIATE(double)
#undef SG_INSTANTIATE

}  // namespace sg::cuda
