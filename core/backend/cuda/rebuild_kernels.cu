// The kernels around a rebuild's list build: the gathers of every per-grain array (the reorder by cell,
// a removal's compaction, the selections of sampling) and the close of a rebuild (the built rows into
// the list, the reference positions, the rebuild flags lowered and counted). A rebuild touches only
// the grains of the replicas whose rebuild flag is raised.
#include "core/backend/cuda/kernels.cuh"

namespace sg::cuda {
namespace {
constexpr int kBlock = 256;
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

template <class T>
__global__ void gather_kernel(const T* in, int in_n, T* out, int out_n, const std::int32_t* order, int rows) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= out_n) return;
  const int src = order[i];
  for (int r = 0; r < rows; ++r)
    out[static_cast<std::size_t>(r) * out_n + i] = in[static_cast<std::size_t>(r) * in_n + src];
}

// The reorder of the flagged replicas' grains: into scratch, then back. The replica of slot i is the
// same before and after (a flagged replica's order permutes its own slots), so reading it from a
// buffer being reordered (the ints' replica row) is safe.
template <class T>
__device__ void gather_rows(const ReorderRows<T>& b, int n, int i, int src) {
  for (int r = 0; r < b.rows; ++r)
    b.scratch[static_cast<std::size_t>(r) * n + i] = b.buf[static_cast<std::size_t>(r) * n + src];
}
template <class T>
__device__ void copy_rows(const ReorderRows<T>& b, int n, int i) {
  for (int r = 0; r < b.rows; ++r)
    b.buf[static_cast<std::size_t>(r) * n + i] = b.scratch[static_cast<std::size_t>(r) * n + i];
}
template <class Real>
__global__ void gather_flagged_kernel(ReorderBuffers<Real> b, int n, const std::int32_t* order, Replicas<Real> rep) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n || !rep.rebuild[rep.of[i]]) return;
  const int src = order[i];
  gather_rows(b.reals, n, i, src), gather_rows(b.ints, n, i, src), gather_rows(b.bytes, n, i, src);
  gather_rows(b.springs, n, i, src);
}
template <class Real>
__global__ void copy_flagged_kernel(ReorderBuffers<Real> b, int n, Replicas<Real> rep) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n || !rep.rebuild[rep.of[i]]) return;
  copy_rows(b.reals, n, i), copy_rows(b.ints, n, i), copy_rows(b.bytes, n, i), copy_rows(b.springs, n, i);
}

// One thread per grain of a flagged replica (column-major list: a warp reads and writes consecutive
// grains per entry).
template <class Real>
__global__ void finish_rebuild_kernel(Grains<Real> g, Neighbors<Real> built, Neighbors<Real> list, int copy,
                                      Replicas<Real> rep, const int* max_count, int* poisoned) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (*max_count > built.capacity) {  // overflow: leave everything for the host to redo
    if (i == 0) *poisoned = 1;
    return;
  }
  if (i >= g.n || !rep.rebuild[rep.of[i]]) return;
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

// After finish_rebuild_kernel has read the flags: lower them, one rebuild counted per replica.
template <class Real>
__global__ void close_rebuild_kernel(Replicas<Real> rep, int capacity, const int* max_count, int* need_rebuild,
                                     unsigned* rebuilds) {
  if (*max_count > capacity) return;  // poisoned: the flags stay for the host's second build
  const int r = blockIdx.x * blockDim.x + threadIdx.x;
  if (r == 0) *need_rebuild = 0;
  if (r < rep.count && rep.rebuild[r]) rep.rebuild[r] = 0, atomicAdd(rebuilds, 1u);
}
}  // namespace

template <class T>
void launch_gather(const T* in, int in_n, T* out, int out_n, const std::int32_t* order, int rows, cudaStream_t s) {
  if (out_n == 0 || rows == 0) return;
  gather_kernel<<<blocks_for(out_n), kBlock, 0, s>>>(in, in_n, out, out_n, order, rows);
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
void launch_reorder_flagged(const ReorderBuffers<Real>& b, int n, const std::int32_t* order, const Replicas<Real>& rep,
                            cudaStream_t s) {
  if (n == 0) return;
  gather_flagged_kernel<<<blocks_for(n), kBlock, 0, s>>>(b, n, order, rep);
  SG_CUDA_LAUNCHED("gather_flagged_kernel");
  copy_flagged_kernel<<<blocks_for(n), kBlock, 0, s>>>(b, n, rep);
  SG_CUDA_LAUNCHED("copy_flagged_kernel");
}
template void launch_reorder_flagged<float>(const ReorderBuffers<float>&, int, const std::int32_t*,
                                            const Replicas<float>&, cudaStream_t);
template void launch_reorder_flagged<double>(const ReorderBuffers<double>&, int, const std::int32_t*,
                                             const Replicas<double>&, cudaStream_t);

template <class Real>
void launch_finish_rebuild(const Grains<Real>& g, const Neighbors<Real>& built, const Neighbors<Real>& list, int copy,
                           const Replicas<Real>& rep, const int* max_count, int* poisoned, int* need_rebuild,
                           unsigned* rebuilds, cudaStream_t s) {
  finish_rebuild_kernel<<<blocks_for(g.n > 0 ? g.n : 1), kBlock, 0, s>>>(g, built, list, copy, rep, max_count,
                                                                         poisoned);
  SG_CUDA_LAUNCHED("finish_rebuild_kernel");
  close_rebuild_kernel<<<blocks_for(rep.count), kBlock, 0, s>>>(rep, built.capacity, max_count, need_rebuild, rebuilds);
  SG_CUDA_LAUNCHED("close_rebuild_kernel");
}
#define SG_FINISH(R)                                                                                      \
  template void launch_finish_rebuild<R>(const Grains<R>&, const Neighbors<R>&, const Neighbors<R>&, int, \
                                         const Replicas<R>&, const int*, int*, int*, unsigned*, cudaStream_t);
SG_FINISH(float)
SG_FINISH(double)
#undef SG_FINISH
}  // namespace sg::cuda
