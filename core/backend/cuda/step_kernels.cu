// Integrator and force kernels: thin wrappers that call the same core/physics functions as the CPU
// backend, one thread per grain.
#include "core/backend/cuda/kernels.cuh"
#include "core/physics/contact_law.h"
#include "core/physics/integrator.h"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

template <class Real>
__global__ void kick_drift_kernel(Grains<Real> g, Real kick_dt, Real drift_dt, Real half_skin2, int* need_rebuild) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  // read the grain's velocity, spin, force, torque, mass, radius (MEM: 14 words)
  Vec3<Real> v{g.vx[i], g.vy[i], g.vz[i]}, w{g.wx[i], g.wy[i], g.wz[i]};
  const Real m = g.mass[i];
  verlet_kick(v, w, Vec3<Real>{g.fx[i], g.fy[i], g.fz[i]}, Vec3<Real>{g.tx[i], g.ty[i], g.tz[i]}, Real(1) / m,
              Real(1) / sphere_inertia(m, g.radius[i]), kick_dt);
  g.vx[i] = v.x, g.vy[i] = v.y, g.vz[i] = v.z;
  g.wx[i] = w.x, g.wy[i] = w.y, g.wz[i] = w.z;
  if (drift_dt == Real(0)) return;
  // drift and compare with the position at the last rebuild (MEM: 6 words read, 3 written)
  Vec3<Real> x{g.x[i], g.y[i], g.z[i]};
  verlet_drift(x, v, drift_dt);
  g.x[i] = x.x, g.y[i] = x.y, g.z[i] = x.z;
  const Vec3<Real> d = x - Vec3<Real>{g.x_ref[i], g.y_ref[i], g.z_ref[i]};
  if (glm::dot(d, d) > half_skin2) *need_rebuild = 1;
}

// One thread per grain sums its contacts in list order: no atomics, same order as the CPU backend.
// kFriction = false is the specialisation for frictionless scenes: only the normal force, no spring
// traffic, no spins read.
template <class Real, bool kFriction>
__global__ void forces_kernel(Grains<Real> g, Neighbors<Real> nb, ForceParams<Real> p) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n || (p.poisoned && *p.poisoned)) return;
  const int n = g.n;
  const Vec3<Real> xi{g.x[i], g.y[i], g.z[i]}, vi{g.vx[i], g.vy[i], g.vz[i]}, wi{g.wx[i], g.wy[i], g.wz[i]};
  const Real ri = g.radius[i], mi = g.mass[i];
  const int mat_i = g.material[i];
  Vec3<Real> force = mi * p.gravity, torque{0, 0, 0};
  int contacts = 0;
  const int count = min(nb.count[i], nb.capacity);
  for (int k = 0; k < count; ++k) {
    const int e = k * n + i;
    const int j = nb.partner[e];
    // read the partner's state (MEM: 11 words, mostly from L1/L2: partners are neighbours in memory)
    ContactPoint<Real> c;
    const PairMaterial<Real>& pm = p.grain_pairs[mat_i * p.n_materials + g.material[j]];
    if constexpr (!kFriction) {
      const Vec3<Real> none{0, 0, 0};
      if (grain_grain_contact(xi, vi, none, ri, mi, Vec3<Real>{g.x[j], g.y[j], g.z[j]},
                              Vec3<Real>{g.vx[j], g.vy[j], g.vz[j]}, none, g.radius[j], g.mass[j], c))
        force += hertz_normal_force(c, pm, p.clamp_normal) * c.normal, ++contacts;
      continue;
    }
    if (!grain_grain_contact(xi, vi, wi, ri, mi, Vec3<Real>{g.x[j], g.y[j], g.z[j]},
                             Vec3<Real>{g.vx[j], g.vy[j], g.vz[j]}, Vec3<Real>{g.wx[j], g.wy[j], g.wz[j]},
                             g.radius[j], g.mass[j], c)) {
      nb.spring[e] = Vec3<Real>{0, 0, 0};
      continue;
    }
    Vec3<Real> spring = nb.spring[e];
    const auto f = hertz_mindlin(c, pm, spring, p.dt, p.clamp_normal);
    nb.spring[e] = spring;
    force += f.force, torque += f.torque, ++contacts;
  }
  for (int w = 0; w < p.n_walls; ++w) {
    ContactPoint<Real> c;
    if constexpr (!kFriction) {
      if (grain_wall_contact(p.walls[w], xi, vi, Vec3<Real>{0, 0, 0}, ri, mi, c))
        force += hertz_normal_force(c, p.wall_pairs[mat_i * p.n_walls + w], p.clamp_normal) * c.normal, ++contacts;
      continue;
    }
    Vec3<Real>* spring = p.wall_spring + static_cast<std::size_t>(w) * n + i;
    if (!grain_wall_contact(p.walls[w], xi, vi, wi, ri, mi, c)) {
      *spring = Vec3<Real>{0, 0, 0};
      continue;
    }
    Vec3<Real> s = *spring;
    const auto f = hertz_mindlin(c, p.wall_pairs[mat_i * p.n_walls + w], s, p.dt, p.clamp_normal);
    *spring = s;
    force += f.force, torque += f.torque, ++contacts;
  }
  g.fx[i] = force.x, g.fy[i] = force.y, g.fz[i] = force.z;
  g.tx[i] = torque.x, g.ty[i] = torque.y, g.tz[i] = torque.z;
  g.contacts[i] = contacts;
}
}  // namespace

template <class Real>
void launch_kick_drift(const Grains<Real>& g, Real kick_dt, Real drift_dt, Real half_skin, int* need_rebuild,
                       cudaStream_t s) {
  if (g.n == 0) return;
  kick_drift_kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, kick_dt, drift_dt, half_skin * half_skin, need_rebuild);
  SG_CUDA_LAUNCHED("kick_drift_kernel");
}

template <class Real>
void launch_forces(const Grains<Real>& g, const Neighbors<Real>& nb, const ForceParams<Real>& p, cudaStream_t s) {
  if (g.n == 0) return;
  if (p.frictionless) forces_kernel<Real, false><<<blocks_for(g.n), kBlock, 0, s>>>(g, nb, p);
  else forces_kernel<Real, true><<<blocks_for(g.n), kBlock, 0, s>>>(g, nb, p);
  SG_CUDA_LAUNCHED("forces_kernel");
}

template void launch_kick_drift<float>(const Grains<float>&, float, float, float, int*, cudaStream_t);
template void launch_kick_drift<double>(const Grains<double>&, double, double, double, int*, cudaStream_t);
template void launch_forces<float>(const Grains<float>&, const Neighbors<float>&, const ForceParams<float>&, cudaStream_t);
template void launch_forces<double>(const Grains<double>&, const Neighbors<double>&, const ForceParams<double>&,
                                    cudaStream_t);

}  // namespace sg::cuda

namespace sg::cuda {
namespace {
template <class Real>
__global__ void relocate_kernel(Grains<Real> g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                                Vec3<Real>* wall_spring, int n_walls) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= k) return;
  const int i = idx[t];
  g.x[i] = pos[3 * t], g.y[i] = pos[3 * t + 1], g.z[i] = pos[3 * t + 2];
  g.vx[i] = g.vy[i] = g.vz[i] = Real(0);
  g.wx[i] = g.wy[i] = g.wz[i] = Real(0);
  const Real m = g.mass[i];
  g.fx[i] = m * gravity.x, g.fy[i] = m * gravity.y, g.fz[i] = m * gravity.z;
  g.tx[i] = g.ty[i] = g.tz[i] = Real(0);
  g.contacts[i] = 0;
  g.reset[i] = 1;
  for (int w = 0; w < n_walls; ++w) wall_spring[static_cast<std::size_t>(w) * g.n + i] = Vec3<Real>{0, 0, 0};
}
}  // namespace

template <class Real>
void launch_relocate(const Grains<Real>& g, const std::int32_t* idx, const Real* pos, int k, Vec3<Real> gravity,
                     Vec3<Real>* wall_spring, int n_walls, cudaStream_t s) {
  if (k == 0) return;
  relocate_kernel<<<(k + 127) / 128, 128, 0, s>>>(g, idx, pos, k, gravity, wall_spring, n_walls);
  SG_CUDA_LAUNCHED("relocate_kernel");
}
template void launch_relocate<float>(const Grains<float>&, const std::int32_t*, const float*, int, Vec3<float>,
                                     Vec3<float>*, int, cudaStream_t);
template void launch_relocate<double>(const Grains<double>&, const std::int32_t*, const double*, int, Vec3<double>,
                                      Vec3<double>*, int, cudaStream_t);
}  // namespace sg::cuda

namespace sg::cuda {
namespace {
template <class Real>
__global__ void find_below_kernel(Grains<Real> g, Real z_cut, std::int32_t* index, int* count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < g.n && g.z[i] < z_cut) index[atomicAdd(count, 1)] = i;
}
}  // namespace

template <class Real>
void launch_find_below(const Grains<Real>& g, Real z_cut, std::int32_t* index, int* count, cudaStream_t s) {
  if (g.n == 0) return;
  find_below_kernel<<<(g.n + 255) / 256, 256, 0, s>>>(g, z_cut, index, count);
  SG_CUDA_LAUNCHED("find_below_kernel");
}
template void launch_find_below<float>(const Grains<float>&, float, std::int32_t*, int*, cudaStream_t);
template void launch_find_below<double>(const Grains<double>&, double, std::int32_t*, int*, cudaStream_t);
}  // namespace sg::cuda
