// Neighbour search on the device: bounding box (CUB reduce), cell keys, CUB radix sort by cell, cell
// ranges, and the Verlet list build that carries tangential springs over by partner id.
#include <cub/cub.cuh>

#include "core/backend/cuda/kernels.cuh"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

// One thread: the shared grid_geometry() of the bounding box (double, as on the CPU).
template <class Real>
__global__ void grid_geometry_kernel(const Real* b, Real max_radius, Real skin, int n, GridGeometry* out) {
  const double lo[3] = {double(b[0]), double(b[1]), double(b[2])}, hi[3] = {double(b[3]), double(b[4]), double(b[5])};
  *out = grid_geometry(lo, hi, 2.0 * double(max_radius) + double(skin), n);
}

template <class Real>
__global__ void cell_keys_kernel(Grains<Real> g, const GridGeometry* grid_ptr, std::uint32_t* keys,
                                 std::int32_t* order) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  keys[i] = static_cast<std::uint32_t>(grid_cell_of(*grid_ptr, g.x[i], g.y[i], g.z[i]));
  order[i] = i;
}

__global__ void cell_ranges_kernel(const std::uint32_t* keys, int n, std::int32_t* start, std::int32_t* end) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t k = keys[i];
  if (i == 0 || keys[i - 1] != k) start[k] = i;
  if (i == n - 1 || keys[i + 1] != k) end[k] = i + 1;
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
template <class Real>
__global__ void build_list_kernel(Grains<Real> g, const GridGeometry* grid_ptr, const std::int32_t* start,
                                  const std::int32_t* end, Real skin, Neighbors<Real> old, int old_n,
                                  const std::int32_t* order, Neighbors<Real> out, int* max_count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const int oi = order ? order[i] : -1;
  NeighborRow<Real> old_row;
  if (oi >= 0 && !g.reset[i]) old_row = column_row(old, old_n, oi);
  const NeighborRow<Real> out_row{out.partner + i, out.partner_id + i, out.spring + i, g.n, out.capacity};
  const int count = build_neighbor_row(g, *grid_ptr, SortedCells{start, end}, i, skin, old_row, out_row);
  out.count[i] = count;
  if (count > out.capacity) atomicMax(max_count, count);
}

struct MinOp {
  template <class T>
  __device__ T operator()(const T& a, const T& b) const {
    return a < b ? a : b;
  }
};
struct MaxOp {
  template <class T>
  __device__ T operator()(const T& a, const T& b) const {
    return a > b ? a : b;
  }
};
}  // namespace

template <class Real>
void launch_bounds(const Grains<Real>& g, Real* out, void* temp, std::size_t& temp_bytes, cudaStream_t s) {
  // With temp == nullptr only the storage size is computed (the largest of the six reductions).
  const Real* arrays[3] = {g.x, g.y, g.z};
  std::size_t need = 0;
  for (int a = 0; a < 3; ++a) {
    std::size_t b = 0;
    SG_CUDA(cub::DeviceReduce::Reduce(nullptr, b, arrays[a], out + a, g.n, MinOp{}, Real(1e30), s));
    need = need > b ? need : b;
    SG_CUDA(cub::DeviceReduce::Reduce(nullptr, b, arrays[a], out + 3 + a, g.n, MaxOp{}, Real(-1e30), s));
    need = need > b ? need : b;
  }
  if (!temp) {
    temp_bytes = need;
    return;
  }
  for (int a = 0; a < 3; ++a) {
    std::size_t b = temp_bytes;
    SG_CUDA(cub::DeviceReduce::Reduce(temp, b, arrays[a], out + a, g.n, MinOp{}, Real(1e30), s));
    b = temp_bytes;
    SG_CUDA(cub::DeviceReduce::Reduce(temp, b, arrays[a], out + 3 + a, g.n, MaxOp{}, Real(-1e30), s));
  }
}

template <class Real>
void launch_grid_geometry(const Real* bounds, Real max_radius, Real skin, int n, GridGeometry* grid, cudaStream_t s) {
  grid_geometry_kernel<<<1, 1, 0, s>>>(bounds, max_radius, skin, n, grid);
  SG_CUDA_LAUNCHED("grid_geometry_kernel");
}

template <class Real>
void launch_cell_keys(const Grains<Real>& g, const GridGeometry* grid, std::uint32_t* keys, std::int32_t* order,
                      cudaStream_t s) {
  if (g.n == 0) return;
  cell_keys_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, grid, keys, order);
  SG_CUDA_LAUNCHED("cell_keys_kernel");
}

void sort_by_cell(std::uint32_t* keys_in, std::uint32_t* keys_out, std::int32_t* order_in, std::int32_t* order_out,
                  int n, int key_bits, void* temp, std::size_t& temp_bytes, cudaStream_t s) {
  SG_CUDA(cub::DeviceRadixSort::SortPairs(temp, temp_bytes, keys_in, keys_out, order_in, order_out, n, 0, key_bits, s));
}

void launch_cell_ranges(const std::uint32_t* sorted_keys, int n, std::int32_t* cell_start, std::int32_t* cell_end,
                        cudaStream_t s) {
  if (n == 0) return;
  cell_ranges_kernel<<<blocks_for(n), kBlock, 0, s>>>(sorted_keys, n, cell_start, cell_end);
  SG_CUDA_LAUNCHED("cell_ranges_kernel");
}

template <class Real>
void launch_build_list(const Grains<Real>& g, const GridGeometry* grid, const std::int32_t* cell_start,
                       const std::int32_t* cell_end, Real skin, const Neighbors<Real>& old, int old_n,
                       const std::int32_t* order, const Neighbors<Real>& out, int* max_count, cudaStream_t s) {
  if (g.n == 0) return;
  build_list_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, grid, cell_start, cell_end, skin, old, old_n, order, out,
                                                       max_count);
  SG_CUDA_LAUNCHED("build_list_kernel");
}

#define SG_INSTANTIATE(R)                                                                                             \
  template void launch_bounds<R>(const Grains<R>&, R*, void*, std::size_t&, cudaStream_t);                            \
  template void launch_grid_geometry<R>(const R*, R, R, int, GridGeometry*, cudaStream_t);                            \
  template void launch_cell_keys<R>(const Grains<R>&, const GridGeometry*, std::uint32_t*, std::int32_t*,             \
                                    cudaStream_t);                                                                    \
  template void launch_build_list<R>(const Grains<R>&, const GridGeometry*, const std::int32_t*, const std::int32_t*, \
                                     R, const Neighbors<R>&, int, const std::int32_t*, const Neighbors<R>&, int*,     \
                                     cudaStream_t);
SG_INSTANTIATE(float)
SG_INSTANTIATE(double)

}  // namespace sg::cuda

namespace sg::cuda {
namespace {
template <class T>
__global__ void gather_kernel(const T* in, int in_n, T* out, int out_n, const std::int32_t* order, int rows) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= out_n) return;
  const int src = order[i];
  for (int r = 0; r < rows; ++r)
    out[static_cast<std::size_t>(r) * out_n + i] = in[static_cast<std::size_t>(r) * in_n + src];
}

// One thread per grain (column-major list: a warp reads and writes consecutive grains per entry).
template <class Real>
__global__ void finish_rebuild_kernel(Grains<Real> g, Neighbors<Real> built, Neighbors<Real> list, int copy,
                                      const int* max_count, int* poisoned, int* need_rebuild, unsigned* rebuilds) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (*max_count > built.capacity) {  // overflow: leave everything for the host to redo
    if (i == 0) *poisoned = 1;
    return;
  }
  if (i == 0) *need_rebuild = 0, ++*rebuilds;
  if (i >= g.n) return;
  if (copy == kCopyList) {
    // copy the built entries (MEM: 20 bytes per entry read and written)
    const int n = g.n, count = built.count[i];
    list.count[i] = count;
    for (int k = 0; k < count; ++k) {
      const int e = k * n + i;
      list.partner[e] = built.partner[e];
      list.partner_id[e] = built.partner_id[e];
      list.spring[e] = built.spring[e];
    }
  }
  g.x_ref[i] = g.x[i], g.y_ref[i] = g.y[i], g.z_ref[i] = g.z[i];
  g.reset[i] = 0;
}
}  // namespace

template <class T>
void launch_gather(const T* in, int in_n, T* out, int out_n, const std::int32_t* order, int rows, cudaStream_t s) {
  if (out_n == 0 || rows == 0) return;
  gather_kernel<<<(out_n + 255) / 256, 256, 0, s>>>(in, in_n, out, out_n, order, rows);
  SG_CUDA_LAUNCHED("gather_kernel");
}
#define SG_GATHER(T) template void launch_gather<T>(const T*, int, T*, int, const std::int32_t*, int, cudaStream_t);
SG_GATHER(float)
SG_GATHER(double)
SG_GATHER(std::int32_t)
SG_GATHER(std::uint8_t)
SG_GATHER(Vec3<float>)
SG_GATHER(Vec3<double>)
#undef SG_GATHER

template <class Real>
void launch_finish_rebuild(const Grains<Real>& g, const Neighbors<Real>& built, const Neighbors<Real>& list, int copy,
                           const int* max_count, int* poisoned, int* need_rebuild, unsigned* rebuilds, cudaStream_t s) {
  finish_rebuild_kernel<<<blocks_for(g.n > 0 ? g.n : 1), kBlock, 0, s>>>(g, built, list, copy, max_count, poisoned,
                                                                         need_rebuild, rebuilds);
  SG_CUDA_LAUNCHED("finish_rebuild_kernel");
}
template void launch_finish_rebuild<float>(const Grains<float>&, const Neighbors<float>&, const Neighbors<float>&, int,
                                           const int*, int*, int*, unsigned*, cudaStream_t);
template void launch_finish_rebuild<double>(const Grains<double>&, const Neighbors<double>&, const Neighbors<double>&,
                                            int, const int*, int*, int*, unsigned*, cudaStream_t);
}  // namespace sg::cuda
