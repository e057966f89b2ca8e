// Neighbour search on the device: bounding box (CUB reduce), cell keys, CUB radix sort by cell, cell
// ranges, and the Verlet list build that carries tangential springs over by partner id.
#include <cub/cub.cuh>

#include "core/backend/cuda/kernels.cuh"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

__device__ int cell_coord(float p, float origin, float size, int dim) {
  const int c = static_cast<int>((p - origin) / size);
  return c < 0 ? 0 : (c >= dim ? dim - 1 : c);
}

// One thread: the same arithmetic (in double) as the host version it replaced, so that the grid does
// not depend on where it is computed.
template <class Real>
__global__ void grid_geometry_kernel(const Real* b, Real max_radius, Real skin, int n, CellGridGeometry* out) {
  double lo[3] = {double(b[0]), double(b[1]), double(b[2])}, ext[3];
  for (int a = 0; a < 3; ++a) ext[a] = n ? double(b[3 + a]) - lo[a] : 0.0, lo[a] = n ? lo[a] : 0.0;
  double cell = 2.0 * double(max_radius) + double(skin);
  const double max_cells = double(max_grid_cells(n));
  auto cells_for = [&](double c) {
    return (floor(ext[0] / c) + 1) * (floor(ext[1] / c) + 1) * (floor(ext[2] / c) + 1);
  };
  while (cells_for(cell) > max_cells) cell *= 1.26;
  CellGridGeometry grid;
  for (int a = 0; a < 3; ++a) {
    grid.origin[a] = static_cast<float>(lo[a]);
    grid.dims[a] = static_cast<int>(floor(ext[a] / cell)) + 1;
  }
  grid.cell_size = static_cast<float>(cell);
  *out = grid;
}

template <class Real>
__global__ void cell_keys_kernel(Grains<Real> g, const CellGridGeometry* grid_ptr, std::uint32_t* keys,
                                 std::int32_t* order) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const CellGridGeometry grid = *grid_ptr;
  const int cx = cell_coord(static_cast<float>(g.x[i]), grid.origin[0], grid.cell_size, grid.dims[0]);
  const int cy = cell_coord(static_cast<float>(g.y[i]), grid.origin[1], grid.cell_size, grid.dims[1]);
  const int cz = cell_coord(static_cast<float>(g.z[i]), grid.origin[2], grid.cell_size, grid.dims[2]);
  keys[i] = static_cast<std::uint32_t>((cz * grid.dims[1] + cy) * grid.dims[0] + cx);
  order[i] = i;
}

__global__ void cell_ranges_kernel(const std::uint32_t* keys, int n, std::int32_t* start, std::int32_t* end) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const std::uint32_t k = keys[i];
  if (i == 0 || keys[i - 1] != k) start[k] = i;
  if (i == n - 1 || keys[i + 1] != k) end[k] = i + 1;
}

// Grains are in cell order (key-sorted). `order[i]` is grain i's index in the old list's numbering.
template <class Real>
__global__ void build_list_kernel(Grains<Real> g, const CellGridGeometry* grid_ptr, const std::int32_t* start,
                                  const std::int32_t* end, Real skin, Neighbors<Real> old, int old_n,
                                  const std::int32_t* order, Neighbors<Real> out, int* max_count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const CellGridGeometry grid = *grid_ptr;
  const int n = g.n;
  const Vec3<Real> xi{g.x[i], g.y[i], g.z[i]};
  const Real ri = g.radius[i];
  const int cx = cell_coord(static_cast<float>(xi.x), grid.origin[0], grid.cell_size, grid.dims[0]);
  const int cy = cell_coord(static_cast<float>(xi.y), grid.origin[1], grid.cell_size, grid.dims[1]);
  const int cz = cell_coord(static_cast<float>(xi.z), grid.origin[2], grid.cell_size, grid.dims[2]);
  const int oi = order ? order[i] : -1;
  const int old_count = (oi >= 0 && !g.reset[i]) ? min(old.count[oi], old.capacity) : 0;
  int count = 0;
  for (int z = max(0, cz - 1); z <= min(grid.dims[2] - 1, cz + 1); ++z)
    for (int y = max(0, cy - 1); y <= min(grid.dims[1] - 1, cy + 1); ++y)
      for (int x = max(0, cx - 1); x <= min(grid.dims[0] - 1, cx + 1); ++x) {
        const int c = (z * grid.dims[1] + y) * grid.dims[0] + x;
        const int b = start[c];
        if (b < 0) continue;
        for (int j = b; j < end[c]; ++j) {
          if (j == i) continue;
          const Vec3<Real> d = xi - Vec3<Real>{g.x[j], g.y[j], g.z[j]};
          const Real reach = ri + g.radius[j] + skin;
          if (glm::dot(d, d) >= reach * reach) continue;
          if (count < out.capacity) {
            const int e = count * n + i;
            const int pid = g.id[j];
            out.partner[e] = j;
            out.partner_id[e] = pid;
            Vec3<Real> spring{0, 0, 0};
            if (!g.reset[j])
              for (int k = 0; k < old_count; ++k)
                if (old.partner_id[k * old_n + oi] == pid) {
                  spring = old.spring[k * old_n + oi];
                  break;
                }
            out.spring[e] = spring;
          }
          ++count;
        }
      }
  out.count[i] = count;
  if (count > out.capacity) atomicMax(max_count, count);
}

struct MinOp {
  template <class T>
  __device__ T operator()(const T& a, const T& b) const { return a < b ? a : b; }
};
struct MaxOp {
  template <class T>
  __device__ T operator()(const T& a, const T& b) const { return a > b ? a : b; }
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
void launch_grid_geometry(const Real* bounds, Real max_radius, Real skin, int n, CellGridGeometry* grid,
                          cudaStream_t s) {
  grid_geometry_kernel<<<1, 1, 0, s>>>(bounds, max_radius, skin, n, grid);
  SG_CUDA_LAUNCHED("grid_geometry_kernel");
}

template <class Real>
void launch_cell_keys(const Grains<Real>& g, const CellGridGeometry* grid, std::uint32_t* keys, std::int32_t* order,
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
void launch_build_list(const Grains<Real>& g, const CellGridGeometry* grid, const std::int32_t* cell_start,
                       const std::int32_t* cell_end, Real skin, const Neighbors<Real>& old, int old_n,
                       const std::int32_t* order, const Neighbors<Real>& out, int* max_count, cudaStream_t s) {
  if (g.n == 0) return;
  build_list_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, grid, cell_start, cell_end, skin, old, old_n, order, out,
                                                        max_count);
  SG_CUDA_LAUNCHED("build_list_kernel");
}

#define SG_INSTANTIATE(R)                                                                                        \
  template void launch_bounds<R>(const Grains<R>&, R*, void*, std::size_t&, cudaStream_t);                      \
  template void launch_grid_geometry<R>(const R*, R, R, int, CellGridGeometry*, cudaStream_t);                  \
  template void launch_cell_keys<R>(const Grains<R>&, const CellGridGeometry*, std::uint32_t*, std::int32_t*,    \
                                    cudaStream_t);                                                               \
  template void launch_build_list<R>(const Grains<R>&, const CellGridGeometry*, const std::int32_t*,             \
                                     const std::int32_t*,                                                        \
                                     R, const Neighbors<R>&, int, const std::int32_t*, const Neighbors<R>&, int*,  \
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
                                      const int* max_count, int* poisoned, int* flags, unsigned* rebuilds) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (*max_count > built.capacity) {  // overflow: leave everything for the host to redo
    if (i == 0) *poisoned = 1;
    return;
  }
  if (i == 0) flags[0] = 0, ++*rebuilds;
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
void launch_finish_rebuild(const Grains<Real>& g, const Neighbors<Real>& built, const Neighbors<Real>& list,
                           int copy, const int* max_count, int* poisoned, int* flags, unsigned* rebuilds,
                           cudaStream_t s) {
  finish_rebuild_kernel<<<blocks_for(g.n > 0 ? g.n : 1), kBlock, 0, s>>>(g, built, list, copy, max_count, poisoned,
                                                                         flags, rebuilds);
  SG_CUDA_LAUNCHED("finish_rebuild_kernel");
}
template void launch_finish_rebuild<float>(const Grains<float>&, const Neighbors<float>&, const Neighbors<float>&,
                                           int, const int*, int*, int*, unsigned*, cudaStream_t);
template void launch_finish_rebuild<double>(const Grains<double>&, const Neighbors<double>&,
                                            const Neighbors<double>&, int, const int*, int*, int*, unsigned*,
                                            cudaStream_t);
}  // namespace sg::cuda
