// The stability check on the device (Backend::check_health, check_replica_health): one thread per
// grain runs check_grain (core/physics/stability.h, the same function the CPU scan calls) over its
// segment's walls and its list partners and keeps the segment's lowest failing index; a fixed-order
// reduction over the segment's chunks gives its energy sums. A segment is a replica, or all grains.
#include "core/backend/cuda/kernels.cuh"
#include "core/physics/stability.h"
#include "core/physics/sphere.h"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
static_assert(kBlock == kReductionChunk, "a reduction's block sums one chunk");
constexpr int kSums = 4;  // kinetic, potential, mass, max v²

template <class Real>
__device__ GrainVerdict<double> check_on_device(const Grains<Real>& g, const Neighbors<Real>& nb, const HealthParams& p,
                                                int i) {
  const int partners = min(nb.count[i], nb.capacity);
  return check_grain(Vec3<double>{g.x[i], g.y[i], g.z[i]}, Vec3<double>{g.vx[i], g.vy[i], g.vz[i]},
                     Vec3<double>{g.wx[i], g.wy[i], g.wz[i]}, double(g.radius[i]), p.lo, p.hi, p.max_speed, p.walls,
                     p.n_walls, p.max_overlap_fraction, partners, [&](int k, Vec3<double>& xj, double& rj, int& j) {
                       j = nb.partner[k * g.n + i];
                       xj = Vec3<double>{g.x[j], g.y[j], g.z[j]};
                       rj = g.radius[j];
                     });
}

// The fastest grain as one 64-bit key: v² (as float, whose bits order like the values for v² ≥ 0) above,
// the complement of the index below, so that the largest key is the lowest index of the fastest.
__device__ unsigned long long fastest_key(double v2, int i) {
  return (static_cast<unsigned long long>(__float_as_uint(static_cast<float>(v2))) << 32) |
         static_cast<unsigned long long>(~static_cast<unsigned>(i));
}

// Block c: chunk c of the segments, checked against its segment's params; the sums and the fastest
// grain's key of the chunk in a fixed order, the lowest failing index of each segment by atomicMin.
template <class Real>
__global__ void health_kernel(Grains<Real> g, Neighbors<Real> nb, Segments seg, const HealthParams* params,
                              double* partial, unsigned long long* keys, int* first_bad) {
  __shared__ double acc[kSums][kBlock];
  __shared__ unsigned long long key[kBlock];
  const int c = blockIdx.x, t = threadIdx.x;
  if (c >= seg.chunks) return;  // the whole block
  const int s = seg.segment[c], i = seg.begin[c] + t;
  const HealthParams& p = params[s];
  const bool mine = p.active && i < seg.begin[c + 1];
  double v[kSums] = {0, 0, 0, 0};
  if (mine) {
    const double m = g.mass[i], r = g.radius[i];
    const double vx = g.vx[i], vy = g.vy[i], vz = g.vz[i], wx = g.wx[i], wy = g.wy[i], wz = g.wz[i];
    const double v2 = vx * vx + vy * vy + vz * vz;
    v[0] = translational_kinetic_energy(m, v2) + rotational_kinetic_energy(m, r, wx * wx + wy * wy + wz * wz);
    v[1] = -m * (p.gravity.x * double(g.x[i]) + p.gravity.y * double(g.y[i]) + p.gravity.z * double(g.z[i]));
    v[2] = m;
    v[3] = v2;
    if (!check_on_device(g, nb, p, i).ok()) atomicMin(first_bad + s, i);
  }
  for (int q = 0; q < kSums; ++q) acc[q][t] = v[q];
  key[t] = mine ? fastest_key(v[3], i) : 0ULL;
  __syncthreads();
  for (int stride = kBlock / 2; stride > 0; stride /= 2) {
    if (t < stride) {
      for (int q = 0; q < 3; ++q) acc[q][t] += acc[q][t + stride];
      acc[3][t] = fmax(acc[3][t], acc[3][t + stride]);
      key[t] = key[t] > key[t + stride] ? key[t] : key[t + stride];
    }
    __syncthreads();
  }
  if (t == 0) {
    for (int q = 0; q < kSums; ++q) partial[c * kSums + q] = acc[q][0];
    keys[c] = key[0];
  }
}

// One thread per segment: its chunks' partials in chunk order, the fastest grain (lowest index with
// the largest v²) and the verdict of the first failing grain.
template <class Real>
__global__ void health_final_kernel(Grains<Real> g, Neighbors<Real> nb, Segments seg, const HealthParams* params,
                                    const double* partial, const unsigned long long* keys, const int* first_bad,
                                    HealthResult* out) {
  const int s = blockIdx.x * blockDim.x + threadIdx.x;
  if (s >= seg.count) return;
  const HealthParams& p = params[s];
  HealthResult r{};
  unsigned long long best = 0;
  const int chunk_begin = seg.first_chunk[s], chunk_end = seg.first_chunk[s + 1];
  for (int b = chunk_begin; b < chunk_end; ++b) {
    for (int q = 0; q < 3; ++q) r.sums[q] += partial[b * kSums + q];
    r.sums[3] = fmax(r.sums[3], partial[b * kSums + 3]);
    best = keys[b] > best ? keys[b] : best;
  }
  r.fastest = p.active && chunk_end > chunk_begin ? static_cast<int>(~static_cast<unsigned>(best & 0xffffffffULL)) : -1;
  r.bad = p.active && first_bad[s] < g.n ? first_bad[s] : -1;
  if (r.bad >= 0) {
    const GrainVerdict<double> v = check_on_device(g, nb, p, r.bad);
    r.issue = static_cast<int>(v.issue), r.value = v.value, r.limit = v.limit;
    r.other = v.other;
    if (v.issue == HealthIssue::GrainOverlap) r.other = g.id[v.other];
  }
  for (int k = 0; k < 2; ++k) {
    const int i = k == 0 ? r.bad : r.fastest;
    if (i < 0) continue;
    r.id[k] = g.id[i];
    r.position[k][0] = g.x[i], r.position[k][1] = g.y[i], r.position[k][2] = g.z[i];
  }
  out[s] = r;
}
}  // namespace

template <class Real>
void launch_health(const Grains<Real>& g, const Neighbors<Real>& nb, const Segments& seg, const HealthParams* params,
                   double* partial, unsigned long long* keys, int* first_bad, HealthResult* out, cudaStream_t s) {
  // Every segment's first failing index starts above any grain's (0x7f7f7f7f).
  SG_CUDA(cudaMemsetAsync(first_bad, 0x7f, sizeof(int) * seg.count, s));
  const int blocks = seg.chunks > 0 ? seg.chunks : 1;  // one chunk a block (none: one that does nothing)
  health_kernel<<<blocks, kBlock, 0, s>>>(g, nb, seg, params, partial, keys, first_bad);
  SG_CUDA_LAUNCHED("health_kernel");
  health_final_kernel<<<(seg.count + kBlock - 1) / kBlock, kBlock, 0, s>>>(g, nb, seg, params, partial, keys, first_bad,
                                                                           out);
  SG_CUDA_LAUNCHED("health_final_kernel");
}
template void launch_health<float>(const Grains<float>&, const Neighbors<float>&, const Segments&, const HealthParams*,
                                   double*, unsigned long long*, int*, HealthResult*, cudaStream_t);
template void launch_health<double>(const Grains<double>&, const Neighbors<double>&, const Segments&,
                                    const HealthParams*, double*, unsigned long long*, int*, HealthResult*,
                                    cudaStream_t);

}  // namespace sg::cuda
