// Integrator and force kernels: one thread per grain, each a call of the per-grain routine that the
// CPU backend's OpenMP loops call too (core/backend/grain_motion.h, grain_forces.h).
#include <cub/cub.cuh>

#include "core/backend/cuda/kernels.cuh"
#include "core/backend/grain_forces.h"
#include "core/backend/grain_motion.h"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

// The closing half kick of a step fused with the opening half kick and the drift of the next
// (half_kicks = 2; kick_grain keeps them two additions, in the CPU's order). The same order, not the
// same bits as the CPU: nvcc contracts each kick into a fused multiply-add, the CPU build does not.
// A grain that moved more than its replica's trigger since the replica's last rebuild raises the
// replica's rebuild flag and *need_rebuild.
template <class Real, bool kSpin, bool kPlanar>
__global__ void kick_drift_kernel(Grains<Real> g, Real half_dt, int half_kicks, Real drift_dt, Replicas<Real> rep,
                                  bool rotation, int* need_rebuild) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  const Vec3<Real> v = kick_grain<Real, kSpin, kPlanar>(g, i, half_dt, half_kicks, rotation);
  if (drift_dt == Real(0)) return;
  // read the replica and its trigger (MEM: 1 word, the trigger from cache)
  const int r = rep.of[i];
  if (drift_grain<Real, kPlanar>(g, i, v, drift_dt) > rep.part[r].trigger2) rep.rebuild[r] = 1, *need_rebuild = 1;
}

// grain_forces() of every grain on its column of the list (entry k of grain i at k * n + i: a warp
// reads consecutive grains) and its wall springs (wall w at w * n + i), with its replica's walls and
// plane.
template <class Real, bool kFriction, bool kSpin, bool kPlanar>
__global__ void forces_kernel(Grains<Real> g, Neighbors<Real> nb, ForceParams<Real> p) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n || (p.poisoned && *p.poisoned)) return;
  // read the replica (MEM: 1 word; its plane from cache)
  const int r = p.replicas.of[i];
  GrainForceModel<Real> model = p.model;
  model.walls += r * model.n_walls;
  model.wall_pairs += r * model.n_materials * model.n_walls;
  model.plane_y = p.replicas.part[r].plane_y;
  grain_forces<Real, kFriction, kSpin, kPlanar>(g, i, column_row(nb, g.n, i), {p.wall_spring + i, g.n}, model);
}
}  // namespace

template <class Real>
void launch_kick_drift(const Grains<Real>& g, const StepVariant& variant, Real half_dt, int half_kicks, Real drift_dt,
                       const Replicas<Real>& rep, int* need_rebuild, cudaStream_t s) {
  if (g.n == 0) return;
  with_motion_variant(variant, [&](auto spin, auto planar) {
    kick_drift_kernel<Real, decltype(spin)::value, decltype(planar)::value>
        <<<blocks_for(g.n), kBlock, 0, s>>>(g, half_dt, half_kicks, drift_dt, rep, variant.rotation, need_rebuild);
  });
  SG_CUDA_LAUNCHED("kick_drift_kernel");
}

template <class Real>
void launch_forces(const Grains<Real>& g, const Neighbors<Real>& nb, const ForceParams<Real>& p, cudaStream_t s) {
  if (g.n == 0) return;
  with_force_variant(p.variant, [&](auto friction, auto spin, auto planar) {
    forces_kernel<Real, decltype(friction)::value, decltype(spin)::value, decltype(planar)::value>
        <<<blocks_for(g.n), kBlock, 0, s>>>(g, nb, p);
  });
  SG_CUDA_LAUNCHED("forces_kernel");
}

template void launch_kick_drift<float>(const Grains<float>&, const StepVariant&, float, int, float,
                                       const Replicas<float>&, int*, cudaStream_t);
template void launch_kick_drift<double>(const Grains<double>&, const StepVariant&, double, int, double,
                                        const Replicas<double>&, int*, cudaStream_t);
template void launch_forces<float>(const Grains<float>&, const Neighbors<float>&, const ForceParams<float>&,
                                   cudaStream_t);
template void launch_forces<double>(const Grains<double>&, const Neighbors<double>&, const ForceParams<double>&,
                                    cudaStream_t);

}  // namespace sg::cuda

namespace sg::cuda {
namespace {
template <class Real>
__global__ void relocate_kernel(Grains<Real> g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                                Vec3<Real>* wall_spring, int n_walls, Replicas<Real> rep, int* need_rebuild) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= k) return;
  const int i = idx[t];
  relocate_grain(g, i, Vec3<Real>{pos[3 * t], pos[3 * t + 1], pos[3 * t + 2]}, gravity, wall_spring + i, g.n, n_walls);
  rep.rebuild[rep.of[i]] = 1, *need_rebuild = 1;  // its replica rebuilds at the next step, dropping its history
}
}  // namespace

template <class Real>
void launch_relocate(const Grains<Real>& g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                     Vec3<Real>* wall_spring, int n_walls, const Replicas<Real>& rep, int* need_rebuild,
                     cudaStream_t s) {
  if (k == 0) return;
  relocate_kernel<<<(k + 127) / 128, 128, 0, s>>>(g, idx, pos, k, gravity, wall_spring, n_walls, rep, need_rebuild);
  SG_CUDA_LAUNCHED("relocate_kernel");
}
template void launch_relocate<float>(const Grains<float>&, const std::int32_t*, const float*, int, Vec3<float>,
                                     Vec3<float>*, int, const Replicas<float>&, int*, cudaStream_t);
template void launch_relocate<double>(const Grains<double>&, const std::int32_t*, const double*, int, Vec3<double>,
                                      Vec3<double>*, int, const Replicas<double>&, int*, cudaStream_t);
}  // namespace sg::cuda

namespace sg::cuda {
namespace {
template <class Real>
__global__ void flag_below_kernel(Grains<Real> g, Real z_cut, std::uint8_t* flags, std::int32_t* iota) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < g.n) flags[i] = g.z[i] < z_cut, iota[i] = i;
}
template <class Real>
__global__ void flag_top_kernel(Grains<Real> g, double min_top, std::uint8_t* flags, std::int32_t* iota) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < g.n) flags[i] = double(g.z[i]) + double(g.radius[i]) >= min_top, iota[i] = i;
}
}  // namespace

template <class Real>
void launch_flag_below(const Grains<Real>& g, Real z_cut, std::uint8_t* flags, std::int32_t* iota, cudaStream_t s) {
  if (g.n == 0) return;
  flag_below_kernel<<<(g.n + 255) / 256, 256, 0, s>>>(g, z_cut, flags, iota);
  SG_CUDA_LAUNCHED("flag_below_kernel");
}
template <class Real>
void launch_flag_top(const Grains<Real>& g, double min_top, std::uint8_t* flags, std::int32_t* iota, cudaStream_t s) {
  if (g.n == 0) return;
  flag_top_kernel<<<(g.n + 255) / 256, 256, 0, s>>>(g, min_top, flags, iota);
  SG_CUDA_LAUNCHED("flag_top_kernel");
}
void select_flagged(const std::int32_t* iota, const std::uint8_t* flags, std::int32_t* out, int* count, int n,
                    void* temp, std::size_t& temp_bytes, cudaStream_t s) {
  SG_CUDA(cub::DeviceSelect::Flagged(temp, temp_bytes, iota, flags, out, count, n, s));
}
#define SG_FLAGS(R)                                                                                    \
  template void launch_flag_below<R>(const Grains<R>&, R, std::uint8_t*, std::int32_t*, cudaStream_t); \
  template void launch_flag_top<R>(const Grains<R>&, double, std::uint8_t*, std::int32_t*, cudaStream_t);
SG_FLAGS(float)
SG_FLAGS(double)
#undef SG_FLAGS
}  // namespace sg::cuda
