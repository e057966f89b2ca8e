// Integrator and force kernels: thin wrappers that call the same core/physics functions as the CPU
// backend, one thread per grain.
#include "core/backend/cuda/kernels.cuh"
#include "core/physics/contact_law.h"
#include "core/physics/integrator.h"

namespace sg::cuda {

namespace {
constexpr int kBlock = 256;
int blocks_for(int n) { return (n + kBlock - 1) / kBlock; }

// A grain's vectors as a kernel variant sees them (the CPU backend's loops see them the same way). In a
// plane (kPlanar) y and v_y are 0 and the spin is about y alone: those components are not read, and
// only differences of positions enter the grain–grain geometry, which are exactly 0 in y. Without spin
// (kSpin = false) no spin is read.
template <bool kPlanar, class Real>
__device__ Vec3<Real> position_of(const Grains<Real>& g, int i) {
  return {g.x[i], kPlanar ? Real(0) : g.y[i], g.z[i]};
}
template <bool kPlanar, class Real>
__device__ Vec3<Real> velocity_of(const Grains<Real>& g, int i) {
  return {g.vx[i], kPlanar ? Real(0) : g.vy[i], g.vz[i]};
}
template <bool kSpin, bool kPlanar, class Real>
__device__ Vec3<Real> spin_of(const Grains<Real>& g, int i) {
  if constexpr (!kSpin) return {0, 0, 0};
  else if constexpr (kPlanar) return {0, g.wy[i], 0};
  else return {g.wx[i], g.wy[i], g.wz[i]};
}

// The closing half kick of a step fused with the opening half kick and the drift of the next. The two
// half kicks stay two additions (half_kicks = 2), in the CPU's order: one kick by dt would round
// otherwise, and the trajectory would then depend on where advance() calls begin and end (the output
// schedule, and Simulation::run's wall-clock slices). The same order, not the same bits as the CPU:
// nvcc contracts each kick into a fused multiply-add, the CPU build does not.
// kSpin = false leaves ω as it is (rotation off, or no torques: μ = 0); kPlanar moves only x, z, v_x,
// v_z and ω_y. The general variant honours rotation = false with 1/I = 0, as the CPU's does.
template <class Real, bool kSpin, bool kPlanar>
__global__ void kick_drift_kernel(Grains<Real> g, Real half_dt, int half_kicks, Real drift_dt, Real trigger2,
                                  bool rotation, int* need_rebuild) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n) return;
  // read the grain's velocity, force, mass (MEM: 7 words; 2D 5) and spin, torque, radius (7 words; 2D 3)
  Vec3<Real> v = velocity_of<kPlanar>(g, i), w = spin_of<kSpin, kPlanar>(g, i);
  const Vec3<Real> force{g.fx[i], kPlanar ? Real(0) : g.fy[i], g.fz[i]};
  Vec3<Real> torque{0, 0, 0};
  if constexpr (kSpin) torque = kPlanar ? Vec3<Real>{0, g.ty[i], 0} : Vec3<Real>{g.tx[i], g.ty[i], g.tz[i]};
  const Real m = g.mass[i];
  const Real inv_inertia = kSpin && rotation ? Real(1) / sphere_inertia(m, g.radius[i]) : Real(0);
  const Real inv_m = Real(1) / m;
  verlet_kick(v, w, force, torque, inv_m, inv_inertia, half_dt);
  if (half_kicks == 2) verlet_kick(v, w, force, torque, inv_m, inv_inertia, half_dt);
  g.vx[i] = v.x, g.vz[i] = v.z;
  if constexpr (!kPlanar) g.vy[i] = v.y;
  if constexpr (kSpin) {
    g.wy[i] = w.y;
    if constexpr (!kPlanar) g.wx[i] = w.x, g.wz[i] = w.z;
  }
  if (drift_dt == Real(0)) return;
  // drift and compare with the position at the last rebuild (MEM: 6 words read, 3 written; 2D 4 and 2)
  Vec3<Real> x = position_of<kPlanar>(g, i);
  verlet_drift(x, v, drift_dt);
  g.x[i] = x.x, g.z[i] = x.z;
  if constexpr (!kPlanar) g.y[i] = x.y;
  const Vec3<Real> d = x - Vec3<Real>{g.x_ref[i], kPlanar ? Real(0) : g.y_ref[i], g.z_ref[i]};
  if (glm::dot(d, d) > trigger2) *need_rebuild = 1;
}

// One thread per grain sums its contacts in list order: no atomics, same order as the CPU backend.
// The variants are the CPU's: kFriction = false evaluates only the normal force (no spring traffic);
// kSpin = false reads no spins and sums no torques (grain_grain_contact / grain_wall_contact<Real,
// false> take the centre velocities as the relative velocity); kPlanar reads no y, v_y, ω_x, ω_z
// (grain–grain geometry with y = 0 for both grains, walls at the plane's y). Components a variant does
// not compute are not written: they keep the 0 they were given at upload and relocation.
template <class Real, bool kFriction, bool kSpin, bool kPlanar>
__global__ void forces_kernel(Grains<Real> g, Neighbors<Real> nb, ForceParams<Real> p) {
  static_assert(kFriction || !kSpin, "the frictionless kernel has no spin");
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= g.n || (p.poisoned && *p.poisoned)) return;
  const int n = g.n;
  const Vec3<Real> xi = position_of<kPlanar>(g, i), vi = velocity_of<kPlanar>(g, i);
  const Vec3<Real> wi = spin_of<kSpin, kPlanar>(g, i);
  const Vec3<Real> xi_wall = kPlanar ? Vec3<Real>{xi.x, p.plane_y, xi.z} : xi;
  const Real ri = g.radius[i], mi = g.mass[i];
  const int mat_i = g.material[i];
  Vec3<Real> force = mi * p.gravity, torque{0, 0, 0};
  int contacts = 0;
  const int count = min(nb.count[i], nb.capacity);
  for (int k = 0; k < count; ++k) {
    const int e = k * n + i;
    const int j = nb.partner[e];
    // read the partner's state (MEM: 11 words; no spin 8, 2D 6 or 7; mostly from L1/L2: partners are
    // neighbours in memory)
    ContactPoint<Real> c;
    const bool touching =
        grain_grain_contact<Real, kSpin>(xi, vi, wi, ri, mi, position_of<kPlanar>(g, j), velocity_of<kPlanar>(g, j),
                                         spin_of<kSpin, kPlanar>(g, j), g.radius[j], g.mass[j], c);
    const PairMaterial<Real>& pm = p.grain_pairs[mat_i * p.n_materials + g.material[j]];
    if constexpr (!kFriction) {
      if (touching) force += hertz_normal_force(c, pm, p.clamp_normal) * c.normal, ++contacts;
      continue;
    }
    if (!touching) {
      nb.spring[e] = Vec3<Real>{0, 0, 0};  // the contact opened: its history is dropped
      continue;
    }
    Vec3<Real> spring = nb.spring[e];
    const auto f = hertz_mindlin(c, pm, spring, p.dt, p.clamp_normal);
    nb.spring[e] = spring;
    force += f.force, ++contacts;
    if constexpr (kSpin) torque += f.torque;
  }
  for (int w = 0; w < p.n_walls; ++w) {
    ContactPoint<Real> c;
    const bool touching = grain_wall_contact<Real, kSpin>(p.walls[w], xi_wall, vi, wi, ri, mi, c);
    const PairMaterial<Real>& pm = p.wall_pairs[mat_i * p.n_walls + w];
    if constexpr (!kFriction) {
      if (touching) force += hertz_normal_force(c, pm, p.clamp_normal) * c.normal, ++contacts;
      continue;
    }
    Vec3<Real>* spring = p.wall_spring + static_cast<std::size_t>(w) * n + i;
    if (!touching) {
      *spring = Vec3<Real>{0, 0, 0};
      continue;
    }
    Vec3<Real> s = *spring;
    const auto f = hertz_mindlin(c, pm, s, p.dt, p.clamp_normal);
    *spring = s;
    force += f.force, ++contacts;
    if constexpr (kSpin) torque += f.torque;
  }
  g.fx[i] = force.x, g.fz[i] = force.z;
  if constexpr (!kPlanar) g.fy[i] = force.y;
  if constexpr (kSpin) {
    g.ty[i] = torque.y;
    if constexpr (!kPlanar) g.tx[i] = torque.x, g.tz[i] = torque.z;
  }
  g.contacts[i] = contacts;
}
}  // namespace

template <class Real>
void launch_kick_drift(const Grains<Real>& g, const StepVariant& variant, Real half_dt, int half_kicks,
                       Real drift_dt, Real trigger, int* need_rebuild, cudaStream_t s) {
  if (g.n == 0) return;
  auto run = [&](auto kernel) {
    kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, half_dt, half_kicks, drift_dt, trigger * trigger,
                                              variant.rotation, need_rebuild);
  };
  if (variant.spin) variant.planar ? run(kick_drift_kernel<Real, true, true>) : run(kick_drift_kernel<Real, true, false>);
  else variant.planar ? run(kick_drift_kernel<Real, false, true>) : run(kick_drift_kernel<Real, false, false>);
  SG_CUDA_LAUNCHED("kick_drift_kernel");
}

template <class Real>
void launch_forces(const Grains<Real>& g, const Neighbors<Real>& nb, const ForceParams<Real>& p, cudaStream_t s) {
  if (g.n == 0) return;
  auto run = [&](auto kernel) { kernel<<<blocks_for(g.n), kBlock, 0, s>>>(g, nb, p); };
  const StepVariant& v = p.variant;
  if (!v.friction) v.planar ? run(forces_kernel<Real, false, false, true>) : run(forces_kernel<Real, false, false, false>);
  else if (!v.spin) v.planar ? run(forces_kernel<Real, true, false, true>) : run(forces_kernel<Real, true, false, false>);
  else v.planar ? run(forces_kernel<Real, true, true, true>) : run(forces_kernel<Real, true, true, false>);
  SG_CUDA_LAUNCHED("forces_kernel");
}

template void launch_kick_drift<float>(const Grains<float>&, const StepVariant&, float, int, float, float, int*,
                                       cudaStream_t);
template void launch_kick_drift<double>(const Grains<double>&, const StepVariant&, double, int, double, double,
                                        int*, cudaStream_t);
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
