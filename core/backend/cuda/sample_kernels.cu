// Sampling kernels: render records, time-series totals, the top layer for recycling and the field
// sums, all computed where the grains are, so that a sample copies a few numbers rather than the state.
// The per-grain formulas are those of core/stats/grain_sample.h, shared with the host accumulators.
#include "core/backend/cuda/kernels.cuh"
#include "core/physics/sphere.h"
#include "core/state/drawn_free_fall.h"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
static_assert(kBlock == kReductionChunk, "a reduction's block sums one chunk");
constexpr int kTotals = 4;

template <class Real>
__device__ GrainSample sample_of(const Grains<Real>& g, int i) {
  return GrainSample{double(g.x[i]),  double(g.y[i]),    double(g.z[i]),      double(g.vx[i]),
                     double(g.vy[i]), double(g.vz[i]),   double(g.fx[i]),     double(g.fy[i]),
                     double(g.fz[i]), double(g.mass[i]), double(g.radius[i]), g.contacts[i]};
}

template <class Real>
__global__ void pack_instances_kernel(Grains<Real> g, GrainInstance* dst, Vec3<double> gravity, double g_norm) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  // read 11 words, write 8 floats (MEM: 32 bytes out)
  const GrainSample s = sample_of(g, i);
  const double speed2 = s.vx * s.vx + s.vy * s.vy + s.vz * s.vz;
  const double drawn =
      g_norm > 0 ? drawn_free_fall_deviation(free_fall_deviation(s, gravity, g_norm), speed2, s.radius, g_norm) : 0.0;
  dst[i] = GrainInstance{float(s.x),  float(s.y),  float(s.z),  float(s.radius),
                         float(s.vx), float(s.vy), float(s.vz), float(drawn)};
}

// Block c: chunk c of the segments, a tree reduction in shared memory: a fixed order, hence the same
// bits every run (and, for a segment, those of the same reduction over its grains alone).
template <class Real>
__global__ void totals_kernel(Grains<Real> g, Segments seg, const double* z_levels, double* partial) {
  __shared__ double acc[kTotals][kBlock];
  const int c = blockIdx.x, t = threadIdx.x;
  if (c >= seg.chunks) return;  // the whole block
  const int i = seg.begin[c] + t;
  const double z_level = z_levels[seg.segment[c]];
  double v[kTotals] = {0, 0, 0, 0};
  if (i < seg.begin[c + 1]) {
    const double m = g.mass[i], r = g.radius[i];
    const double vx = g.vx[i], vy = g.vy[i], vz = g.vz[i], wx = g.wx[i], wy = g.wy[i], wz = g.wz[i];
    v[0] = translational_kinetic_energy(m, vx * vx + vy * vy + vz * vz);
    v[1] = rotational_kinetic_energy(m, r, wx * wx + wy * wy + wz * wz);
    v[2] = g.contacts[i];
    v[3] = double(g.z[i]) > z_level ? 1.0 : 0.0;
  }
  for (int q = 0; q < kTotals; ++q) acc[q][t] = v[q];
  __syncthreads();
  for (int stride = kBlock / 2; stride > 0; stride /= 2) {
    if (t < stride) {
      for (int q = 0; q < kTotals; ++q) acc[q][t] += acc[q][t + stride];
    }
    __syncthreads();
  }
  if (t == 0)
    for (int q = 0; q < kTotals; ++q) partial[c * kTotals + q] = acc[q][0];
}

// One thread per segment sums its chunks' partials in chunk order.
__global__ void totals_final_kernel(const double* partial, Segments seg, double* out) {
  const int s = blockIdx.x * blockDim.x + threadIdx.x;
  if (s >= seg.count) return;
  double v[kTotals] = {0, 0, 0, 0};
  for (int b = seg.first_chunk[s]; b < seg.first_chunk[s + 1]; ++b)
    for (int q = 0; q < kTotals; ++q) v[q] += partial[b * kTotals + q];
  for (int q = 0; q < kTotals; ++q) out[s * kTotals + q] = v[q];
}

// Each grain's field cell as a sort key: its replica's first cell plus k * nu + i of its replica's grid
// (outside the grid: `cells`, the total, which sorts last).
template <class Real>
__global__ void field_keys_kernel(Grains<Real> g, FieldGrids grids, std::uint32_t cells, std::uint32_t* keys,
                                  std::int32_t* order) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const int r = grids.replica_of[i];
  double vu = 0;
  const int c = field_cell(grids.grid[r], sample_of(g, i), &vu);
  keys[i] = c < 0 ? cells : grids.first_cell[r] + static_cast<std::uint32_t>(c);
  order[i] = i;
}

// The first slot of the sorted keys holding a key >= c.
__device__ int first_slot(const std::uint32_t* keys, int n, std::uint32_t c) {
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (keys[mid] < c) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

// The replica whose cells hold cell c: the last r with first_cell[r] <= c.
__device__ int replica_of_cell(const FieldGrids& grids, std::uint32_t c) {
  int lo = 0, hi = grids.replicas - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (grids.first_cell[mid] <= c) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

// One thread per field cell adds its grains (sorted by cell; within a cell in grain order, the radix
// sort being stable) to the cell's sums one after another: a fixed order, so the same bits every run,
// where atomics would add in the order the grains happen to arrive. A replica's grains are in the order
// they have alone, so each replica's sums are its own run's bits.
template <class Real>
__global__ void field_cell_sums_kernel(Grains<Real> g, FieldGrids grids, Vec3<double> gravity, double g_norm,
                                       const double* eps, int n_eps, const std::uint32_t* keys,
                                       const std::int32_t* order, int cells, double* sums) {
  const int c = blockIdx.x * blockDim.x + threadIdx.x;
  if (c >= cells) return;
  const int begin = first_slot(keys, g.n, c), end = first_slot(keys, g.n, c + 1);
  if (begin == end) return;
  const FieldGridParams grid = grids.grid[replica_of_cell(grids, c)];
  double* sum = sums + static_cast<std::size_t>(c) * (kFieldSumsFixed + n_eps);
  for (int k = begin; k < end; ++k) {
    const GrainSample s = sample_of(g, order[k]);
    double vu = 0, one[kFieldSumsFixed];
    field_cell(grid, s, &vu);
    field_sums_of(s, vu, one);
    for (int q = 0; q < kFieldSumsFixed; ++q) sum[q] += one[q];
    const double dev = free_fall_deviation(s, gravity, g_norm);
    for (int e = 0; e < n_eps; ++e)
      if (dev < eps[e]) sum[kFieldSumsFixed + e] += 1.0;
  }
}

int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }
}  // namespace

template <class Real>
void launch_pack_instances(const Grains<Real>& g, GrainInstance* dst, Vec3<double> gravity, cudaStream_t s) {
  if (g.n == 0) return;
  pack_instances_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, dst, gravity, sqrt(glm::dot(gravity, gravity)));
  SG_CUDA_LAUNCHED("pack_instances_kernel");
}

template <class Real>
void launch_totals(const Grains<Real>& g, const Segments& seg, const double* z_level, double* partial, double* out,
                   cudaStream_t s) {
  const int blocks = seg.chunks > 0 ? seg.chunks : 1;  // one chunk a block (none: one that does nothing)
  totals_kernel<<<blocks, kBlock, 0, s>>>(g, seg, z_level, partial);
  SG_CUDA_LAUNCHED("totals_kernel");
  totals_final_kernel<<<blocks_for(seg.count), kBlock, 0, s>>>(partial, seg, out);
  SG_CUDA_LAUNCHED("totals_final_kernel");
}

template <class Real>
void launch_sample_fields(const Grains<Real>& g, const FieldGrids& grids, int cells, Vec3<double> gravity,
                          const double* eps, int n_eps, double* sums, FieldSortBuffers b, cudaStream_t s) {
  if (g.n == 0) return;
  int bits = 1;
  while (bits < 32 && (1ULL << bits) <= static_cast<unsigned long long>(cells)) ++bits;  // keys 0 … cells
  field_keys_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, grids, static_cast<std::uint32_t>(cells), b.keys, b.order);
  SG_CUDA_LAUNCHED("field_keys_kernel");
  std::size_t bytes = b.temp_bytes;
  sort_by_cell(b.keys, b.keys_sorted, b.order, b.order_sorted, g.n, bits, b.temp, bytes, s);
  field_cell_sums_kernel<<<blocks_for(cells), kBlock, 0, s>>>(g, grids, gravity, sqrt(glm::dot(gravity, gravity)), eps,
                                                              n_eps, b.keys_sorted, b.order_sorted, cells, sums);
  SG_CUDA_LAUNCHED("field_cell_sums_kernel");
}

std::size_t field_sort_temp_bytes(int n) {
  std::size_t bytes = 0;
  sort_by_cell(nullptr, nullptr, nullptr, nullptr, n, 32, nullptr, bytes, nullptr);
  return bytes;
}

#define SG_SAMPLING(R)                                                                                              \
  template void launch_pack_instances<R>(const Grains<R>&, GrainInstance*, Vec3<double>, cudaStream_t);             \
  template void launch_totals<R>(const Grains<R>&, const Segments&, const double*, double*, double*, cudaStream_t); \
  template void launch_sample_fields<R>(const Grains<R>&, const FieldGrids&, int, Vec3<double>, const double*, int, \
                                        double*, FieldSortBuffers, cudaStream_t);
SG_SAMPLING(float)
SG_SAMPLING(double)
#undef SG_SAMPLING

}  // namespace sg::cuda
