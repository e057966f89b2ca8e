// CudaBackend<Real>: set-up, the step sequence, host views and commands (the rebuild is in
// cuda_rebuild.cu), and the factory.
#include "core/backend/cuda/cuda_backend_impl.cuh"
#include "core/backend/pair_tables.h"

namespace sg {

namespace cuda {
bool debug_sync_enabled() {
  static const bool on = [] {
    const char* v = std::getenv("SANDGLASS_CUDA_DEBUG");
    return v && *v && std::string(v) != "0";
  }();
  return on;
}
}  // namespace cuda

namespace cuda_detail {

template <class Real>
cuda::Grains<Real> CudaBackend<Real>::grains() {
  cuda::Grains<Real> g;
  g.n = n_;
  Real** r[kReals] = {&g.x,  &g.y,  &g.z,  &g.vx, &g.vy, &g.vz,     &g.wx,   &g.wy,    &g.wz,    &g.fx,
                      &g.fy, &g.fz, &g.tx, &g.ty, &g.tz, &g.radius, &g.mass, &g.x_ref, &g.y_ref, &g.z_ref};
  for (int a = 0; a < kReals; ++a) *r[a] = real(a);
  g.material = ints_.data(), g.id = ints_.data() + n_, g.contacts = ints_.data() + 2 * static_cast<std::size_t>(n_);
  g.reset = reset_.data();
  return g;
}

template <class Real>
CudaBackend<Real>::CudaBackend(const Scene& scene, const BackendOptions& opt)
    : n_(static_cast<int>(scene.grains.size())),
      n_materials_(static_cast<int>(scene.materials.size())),
      dt_(static_cast<Real>(scene.dt)),
      gravity_(Vec3<Real>(scene.gravity)),
      clamp_normal_(scene.normal_model == NormalForceModel::NonAttractive),
      dt_seconds_(scene.dt) {
  SG_CUDA(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
  SG_CUDA(cudaEventCreate(&start_));
  SG_CUDA(cudaEventCreate(&stop_));
  const char* prof = std::getenv("SANDGLASS_PROFILE");
  profile_ = prof && *prof && std::string(prof) != "0";
  const char* graph = std::getenv("SANDGLASS_CUDA_GRAPH");
  use_graph_ = opt.cuda_graph && !profile_ && !cuda::debug_sync_enabled() && !(graph && std::string(graph) == "0");
  tight_list_ = opt.tight_list;
  // Pinned mirrors of the control words and the staged step count of the graph.
  SG_CUDA(cudaMallocHost(reinterpret_cast<void**>(&host_control_), sizeof(ControlWords)));
  SG_CUDA(cudaMallocHost(reinterpret_cast<void**>(&staged_steps_), sizeof(unsigned long long)));
  // Upload the grains.
  std::vector<Real> h(static_cast<std::size_t>(kReals) * n_);
  std::vector<std::int32_t> hi(static_cast<std::size_t>(kInts) * n_);
  double dmax = 0;
  for (int i = 0; i < n_; ++i) {
    const ExplicitGrain& gr = scene.grains[i];
    const double m = sphere_mass(scene.materials[gr.material].density, gr.radius);
    const double vals[kReals] = {gr.position.x,
                                 gr.position.y,
                                 gr.position.z,
                                 gr.velocity.x,
                                 gr.velocity.y,
                                 gr.velocity.z,
                                 gr.angular_velocity.x,
                                 gr.angular_velocity.y,
                                 gr.angular_velocity.z,
                                 m * scene.gravity.x,
                                 m * scene.gravity.y,
                                 m * scene.gravity.z,
                                 0,
                                 0,
                                 0,
                                 gr.radius,
                                 m,
                                 gr.position.x,
                                 gr.position.y,
                                 gr.position.z};
    for (int a = 0; a < kReals; ++a) h[static_cast<std::size_t>(a) * n_ + i] = static_cast<Real>(vals[a]);
    hi[i] = gr.material, hi[n_ + i] = i, hi[2 * static_cast<std::size_t>(n_) + i] = 0;
    dmax = std::max(dmax, 2.0 * gr.radius);
  }
  reals_.upload(h);
  ints_.upload(hi);
  reset_.resize(n_);
  reset_.zero(stream_);
  max_radius_ = static_cast<Real>(0.5 * dmax);
  skin_ = static_cast<Real>(scene.neighbor_skin * dmax);
  trigger_ = static_cast<Real>(scene.rebuild_trigger * scene.neighbor_skin * dmax);

  // Pair tables and walls, computed on the host exactly as for the CPU backend.
  grain_pairs_.upload(grain_pair_table<Real>(scene));
  for (const auto& w : scene.walls) {
    Wall<Real> d;
    d.kind = w.kind, d.origin = Vec3<Real>(w.origin), d.normal = Vec3<Real>(w.normal);
    d.axis_u = Vec3<Real>(w.axis_u), d.axis_v = Vec3<Real>(w.axis_v);
    d.half_u = static_cast<Real>(w.half_u), d.half_v = static_cast<Real>(w.half_v);
    d.slot_half_width = static_cast<Real>(w.slot_half_width), d.slot_open = w.slot_open, d.material = w.material;
    walls_.push_back(d);
  }
  walls_dev_.upload(walls_);
  wall_pairs_.upload(wall_pair_table<Real>(scene));
  variant_ = choose_step_variant(scene, opt.specialise);  // the CPU backend's choice
  plane_y_ = n_ ? static_cast<Real>(scene.grains[0].position.y) : Real(0);
  wall_spring_.resize(walls_.size() * n_);
  wall_spring_.zero(stream_);
  control_.resize(1);
  control_.zero(stream_);
  size_scratch();
  rebuild(nullptr);
  compute_forces();
  SG_CUDA(cudaStreamSynchronize(stream_));
}

template <class Real>
int CudaBackend<Real>::read_flag(int* device_flag) {
  int* host = &host_control_->need_rebuild;  // any word of the mirror will do as the landing spot
  SG_CUDA(cudaMemcpyAsync(host, device_flag, sizeof(int), cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
  return *host;
}

template <class Real>
void CudaBackend<Real>::kick_drift(int half_kicks, Real drift_dt) {
  cuda::launch_kick_drift(grains(), variant_, Real(0.5) * dt_, half_kicks, drift_dt, trigger_, need_rebuild(), stream_);
}

template <class Real>
void CudaBackend<Real>::compute_forces(const int* poisoned) {
  cuda::ForceParams<Real> p;
  GrainForceModel<Real>& m = p.model;
  m.gravity = gravity_, m.dt = dt_, m.clamp_normal = clamp_normal_;
  m.n_materials = n_materials_, m.grain_pairs = grain_pairs_.data();
  m.n_walls = static_cast<int>(walls_.size()), m.walls = walls_dev_.data(), m.wall_pairs = wall_pairs_.data();
  m.plane_y = plane_y_;
  p.wall_spring = wall_spring_.data();
  p.variant = variant_;
  p.poisoned = poisoned;
  cuda::launch_forces(grains(), list_.view(), p, stream_);
}

template <class Real>
void CudaBackend<Real>::phase_done(int phase) {
  if (!profile_) return;
  SG_CUDA(cudaStreamSynchronize(stream_));
  const auto now = std::chrono::steady_clock::now();
  phase_total_[phase] += std::chrono::duration<double>(now - phase_start_).count();
  phase_start_ = now;
}

template <class Real>
std::vector<std::pair<std::string, double>> CudaBackend<Real>::phase_seconds() const {
  if (!profile_) return {};
  return {{"kick+drift", phase_total_[kKickDrift]},
          {"rebuild check (flag to host)", phase_total_[kRebuildCheck]},
          {"neighbour rebuild (sort, reorder, list)", phase_total_[kRebuild]},
          {"forces", phase_total_[kForces]}};
}

template <class Real>
void CudaBackend<Real>::host_step(int half_kicks) {
  kick_drift(half_kicks, dt_);
  phase_done(kKickDrift);
  const bool rebuild_due = force_rebuild_ || read_flag(need_rebuild());
  phase_done(kRebuildCheck);
  if (rebuild_due) {
    rebuild(nullptr);
    phase_done(kRebuild);
  }
  compute_forces();
  phase_done(kForces);
  time_ += dt_seconds_;
  ++counters_.steps;
}

template <class Real>
void CudaBackend<Real>::advance(std::uint64_t steps) {
  if (steps == 0) return;
  SG_CUDA(cudaEventRecord(start_, stream_));
  phase_start_ = std::chrono::steady_clock::now();
  // The first step on the host: it applies a rebuild that a command asked for, and its kick is the
  // opening half kick. The closing half kick of each step is fused with the next step's opening one.
  host_step(1);
  std::uint64_t left = steps - 1;
  if (use_graph_) {
    while (left > 0) left = graph_steps(left);
  } else {
    for (; left > 0; --left) host_step(2);
  }
  kick_drift(1, Real(0));
  phase_done(kKickDrift);
  SG_CUDA(cudaEventRecord(stop_, stream_));
  SG_CUDA(cudaEventSynchronize(stop_));
  float ms = 0;
  SG_CUDA(cudaEventElapsedTime(&ms, start_, stop_));
  device_seconds_ += 1e-3 * ms;
}

template <class Real>
void CudaBackend<Real>::download_state(const DeviceBuffer<Real>& reals, const DeviceBuffer<std::int32_t>& ints, int n,
                                       ParticleState& out) {
  out.resize(n);
  std::vector<double>* dst[kStateReals] = {&out.x,  &out.y,  &out.z,  &out.vx,     &out.vy,  &out.vz,
                                           &out.wx, &out.wy, &out.wz, &out.fx,     &out.fy,  &out.fz,
                                           &out.tx, &out.ty, &out.tz, &out.radius, &out.mass};
  std::vector<Real> tmp;
  reals.download(tmp);
  for (int a = 0; a < kStateReals; ++a)
    std::copy(tmp.begin() + static_cast<std::ptrdiff_t>(a) * n, tmp.begin() + static_cast<std::ptrdiff_t>(a + 1) * n,
              dst[a]->begin());
  std::vector<std::int32_t> ti;
  ints.download(ti);
  std::vector<std::int32_t>* dsti[kInts] = {&out.material, &out.id, &out.contacts};
  for (int a = 0; a < kInts; ++a)
    std::copy(ti.begin() + static_cast<std::ptrdiff_t>(a) * n, ti.begin() + static_cast<std::ptrdiff_t>(a + 1) * n,
              dsti[a]->begin());
}

template <class Real>
ParticleView CudaBackend<Real>::host_view() {
  // One download per state: repeated views between steps reuse it.
  if (host_copy_step_ != counters_.steps || host_.size() != static_cast<std::size_t>(n_)) {
    SG_CUDA(cudaStreamSynchronize(stream_));
    download_state(reals_, ints_, n_, host_);
    host_copy_step_ = counters_.steps;
    ++counters_.host_copies;
  }
  return make_host_view(host_);
}

template <class Real>
ResidentView CudaBackend<Real>::resident_view() {
  // Whoever reads the arrays (another stream, another library) sees the finished step.
  SG_CUDA(cudaStreamSynchronize(stream_));
  ResidentView v;
  v.space = MemorySpace::Device;
  v.scalar = sizeof(Real) == 4 ? ScalarType::Float32 : ScalarType::Float64;
  v.count = static_cast<std::size_t>(n_);
  const cuda::Grains<Real> g = grains();
  v.x = g.x, v.y = g.y, v.z = g.z, v.vx = g.vx, v.vy = g.vy, v.vz = g.vz, v.wx = g.wx, v.wy = g.wy, v.wz = g.wz;
  v.fx = g.fx, v.fy = g.fy, v.fz = g.fz, v.radius = g.radius, v.mass = g.mass;
  v.material = g.material, v.id = g.id, v.contacts = g.contacts;
  return v;
}

template <class Real>
void CudaBackend<Real>::set_slot_open(int wall, bool open) {
  if (wall < 0 || wall >= static_cast<int>(walls_.size())) throw std::out_of_range("set_slot_open: no such wall");
  walls_[wall].slot_open = open;  // acts from the next force evaluation, as on the CPU
  SG_CUDA(cudaMemcpyAsync(walls_dev_.data() + wall, &walls_[wall], sizeof(Wall<Real>), cudaMemcpyHostToDevice,
                          stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
}

template <class Real>
void CudaBackend<Real>::relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) {
  if (index.empty()) return;
  std::vector<std::int32_t> idx(index.begin(), index.end());
  std::vector<Real> pos;
  for (const auto& p : position) pos.insert(pos.end(), {Real(p.x), Real(p.y), Real(p.z)});
  DeviceBuffer<std::int32_t> didx;
  DeviceBuffer<Real> dpos;
  didx.upload(idx);
  dpos.upload(pos);
  cuda::launch_relocate(grains(), didx.data(), dpos.data(), static_cast<int>(idx.size()), gravity_, wall_spring_.data(),
                        static_cast<int>(walls_.size()), stream_);
  SG_CUDA(cudaStreamSynchronize(stream_));
  force_rebuild_ = true;
  host_copy_step_ = ~0ULL;
}

template <class Real>
void CudaBackend<Real>::remove_grains(const std::vector<char>& keep) {
  std::vector<std::int32_t> order;
  for (std::size_t i = 0; i < keep.size(); ++i)
    if (keep[i]) order.push_back(static_cast<std::int32_t>(i));
  rebuild(&order);
  host_copy_step_ = ~0ULL;
}

template class CudaBackend<float>;
template class CudaBackend<double>;

}  // namespace cuda_detail

using cuda_detail::CudaBackend;

bool cuda_device_usable(std::string* reason) {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess || count == 0) {
    if (reason)
      *reason = e != cudaSuccess ? std::string("no usable CUDA device (") + cudaGetErrorString(e) + ")"
                                 : std::string("no CUDA device present");
    cudaGetLastError();  // clear the sticky error for later calls
    return false;
  }
  return true;
}

std::string cuda_device_name() {
  int dev = 0;
  cudaDeviceProp p{};
  if (cudaGetDevice(&dev) != cudaSuccess || cudaGetDeviceProperties(&p, dev) != cudaSuccess) {
    cudaGetLastError();
    return "";
  }
  return std::string(p.name) + ", " + std::to_string(p.totalGlobalMem >> 30) + " GiB, sm_" + std::to_string(p.major) +
         std::to_string(p.minor) + ", " + std::to_string(p.multiProcessorCount) + " SMs";
}

std::unique_ptr<Backend> make_cuda_backend(const std::vector<Scene>& replicas, const BackendOptions& opt) {
  if (replicas.size() != 1)
    throw std::runtime_error("--backend cuda: this build's CUDA backend runs one replica per run; run replicas with "
                             "--backend cpu");
  const Scene& scene = replicas[0];
  std::string why;
  if (!cuda_device_usable(&why)) throw std::runtime_error("--backend cuda: not available: " + why);
  if (opt.precision == "double") return std::make_unique<CudaBackend<double>>(scene, opt);
  if (opt.precision == "float" || opt.precision.empty()) return std::make_unique<CudaBackend<float>>(scene, opt);
  throw std::runtime_error("--precision: \"" + opt.precision + "\" is not one of float, double");
}

}  // namespace sg
