// CudaBackend<Real>: set-up of the replicas, the step sequence, host views and commands (the rebuild
// is in cuda_rebuild.cu), and the factory.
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
cuda::Replicas<Real> CudaBackend<Real>::replicas() {
  cuda::Replicas<Real> r;
  r.count = replicas_;
  r.of = ints_.data() + static_cast<std::size_t>(kReplicaRow) * n_;
  r.first = first_dev_.data(), r.part = parts_dev_.data();
  r.rebuild = rebuild_flags_.data(), r.shift = shift_dev_.data();
  return r;
}

template <class Real>
std::size_t CudaBackend<Real>::replica_first(int r) const {
  if (r < 0 || r > replicas_) throw std::out_of_range("replica_first: no such replica");
  return first_[r];
}

template <class Real>
CudaBackend<Real>::CudaBackend(const std::vector<Scene>& replicas, const BackendOptions& opt)
    : n_materials_(static_cast<int>(replicas.at(0).materials.size())),
      n_walls_(static_cast<int>(replicas[0].walls.size())),
      dt_(static_cast<Real>(replicas[0].dt)),
      gravity_(Vec3<Real>(replicas[0].gravity)),
      clamp_normal_(replicas[0].normal_model == NormalForceModel::NonAttractive),
      dt_seconds_(replicas[0].dt) {
  // The replicas share everything but their grains and walls, and the walls' number: every replica's
  // wall w is row w of its walls and springs.
  check_replicas_share_physics(replicas, opt.specialise, "cuda");
  for (std::size_t r = 1; r < replicas.size(); ++r)
    if (static_cast<int>(replicas[r].walls.size()) != n_walls_)
      throw std::invalid_argument("cuda backend: replica " + std::to_string(r) + " has " +
                                  std::to_string(replicas[r].walls.size()) + " walls, replica 0 has " +
                                  std::to_string(n_walls_) +
                                  "; the CUDA backend's replicas may differ in their walls' geometry, not in their "
                                  "number");
  replicas_ = static_cast<int>(replicas.size());
  std::vector<std::size_t> first{0};
  for (const Scene& s : replicas) first.push_back(first.back() + s.grains.size());
  if (first.back() > 0x7fffffffULL) throw std::length_error("cuda backend: more grains than an int numbers");
  n_ = static_cast<int>(first.back());

  SG_CUDA(cudaStreamCreateWithFlags(&stream_, cudaStreamNonBlocking));
  SG_CUDA(cudaEventCreate(&start_));
  SG_CUDA(cudaEventCreate(&stop_));
  const char* prof = std::getenv("SANDGLASS_PROFILE");
  profile_ = prof && *prof && std::string(prof) != "0";
  const char* graph = std::getenv("SANDGLASS_CUDA_GRAPH");
  use_graph_ = opt.cuda_graph && !profile_ && !cuda::debug_sync_enabled() && !(graph && std::string(graph) == "0");
  const char* policy = std::getenv("SANDGLASS_CUDA_REBUILD");
  rebuild_all_ = policy && std::string(policy) == "all";
  const char* sort = std::getenv("SANDGLASS_CUDA_SORT");
  if (sort && *sort && std::string(sort) != "segmented" && std::string(sort) != "global")
    throw std::invalid_argument("SANDGLASS_CUDA_SORT = \"" + std::string(sort) +
                                "\": allowed are \"segmented\" (the default: each rebuilt replica sorted on its own) "
                                "and \"global\" (one sort of all grains)");
  segmented_sort_ = !(sort && std::string(sort) == "global");
  tight_list_ = opt.tight_list;
  // Pinned mirrors of the control words and the staged step count of the graph.
  SG_CUDA(cudaMallocHost(reinterpret_cast<void**>(&host_control_), sizeof(ControlWords)));
  SG_CUDA(cudaMallocHost(reinterpret_cast<void**>(&staged_steps_), sizeof(unsigned long long)));
  // Upload the grains, replica after replica; ids are numbered within each replica.
  std::vector<Real> h(static_cast<std::size_t>(kReals) * n_);
  std::vector<std::int32_t> hi(static_cast<std::size_t>(kInts) * n_);
  for (int r = 0; r < replicas_; ++r) {
    const Scene& scene = replicas[r];
    double dmax = 0;
    for (std::size_t k = 0; k < scene.grains.size(); ++k) {
      const ExplicitGrain& gr = scene.grains[k];
      const std::size_t i = first[r] + k;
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
      const std::int32_t ints[kInts] = {gr.material, static_cast<std::int32_t>(k), 0, r};
      for (int a = 0; a < kInts; ++a) hi[static_cast<std::size_t>(a) * n_ + i] = ints[a];
      dmax = std::max(dmax, 2.0 * gr.radius);
    }
    cuda::ReplicaPart<Real> part;
    part.max_radius = static_cast<Real>(0.5 * dmax);
    part.skin = static_cast<Real>(scene.neighbor_skin * dmax);
    const Real trigger = static_cast<Real>(scene.rebuild_trigger * scene.neighbor_skin * dmax);
    part.trigger2 = trigger * trigger;
    part.plane_y = scene.grains.empty() ? Real(0) : static_cast<Real>(scene.grains[0].position.y);
    parts_.push_back(part);
  }
  reals_.upload(h);
  ints_.upload(hi);
  reset_.resize(n_);
  reset_.zero(stream_);
  parts_dev_.upload(parts_, stream_);

  // Pair tables and walls, computed on the host exactly as for the CPU backend; walls and wall pairs
  // replica after replica.
  grain_pairs_.upload(grain_pair_table<Real>(replicas[0]));
  std::vector<PairMaterial<Real>> wall_pairs;
  for (const Scene& scene : replicas) {
    for (const auto& w : scene.walls) {
      Wall<Real> d;
      d.kind = w.kind, d.origin = Vec3<Real>(w.origin), d.normal = Vec3<Real>(w.normal);
      d.axis_u = Vec3<Real>(w.axis_u), d.axis_v = Vec3<Real>(w.axis_v);
      d.half_u = static_cast<Real>(w.half_u), d.half_v = static_cast<Real>(w.half_v);
      d.slot_half_width = static_cast<Real>(w.slot_half_width), d.slot_open = w.slot_open, d.material = w.material;
      walls_.push_back(d);
    }
    const std::vector<PairMaterial<Real>> t = wall_pair_table<Real>(scene);
    wall_pairs.insert(wall_pairs.end(), t.begin(), t.end());
  }
  walls_dev_.upload(walls_);
  wall_pairs_.upload(wall_pairs);
  variant_ = choose_step_variant(replicas[0], opt.specialise);  // the CPU backend's choice
  wall_spring_.resize(static_cast<std::size_t>(n_walls_) * n_);
  wall_spring_.zero(stream_);
  control_.resize(1);
  control_.zero(stream_);
  // Every replica is built at the first rebuild.
  rebuild_flags_.upload(std::vector<int>(replicas_, 1), stream_);
  shift_dev_.resize(replicas_);
  shift_dev_.zero(stream_);
  set_layout(first);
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
  cuda::launch_kick_drift(grains(), variant_, Real(0.5) * dt_, half_kicks, drift_dt, replicas(), need_rebuild(),
                          stream_);
}

template <class Real>
void CudaBackend<Real>::compute_forces(const int* poisoned) {
  cuda::ForceParams<Real> p;
  GrainForceModel<Real>& m = p.model;
  m.gravity = gravity_, m.dt = dt_, m.clamp_normal = clamp_normal_;
  m.n_materials = n_materials_, m.grain_pairs = grain_pairs_.data();
  m.n_walls = n_walls_, m.walls = walls_dev_.data(), m.wall_pairs = wall_pairs_.data();  // replica 0's
  p.replicas = replicas();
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
  const bool rebuild_due = read_flag(need_rebuild());  // a grain passed its trigger, or a command asks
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
  std::vector<std::int32_t>* dsti[kStateInts] = {&out.material, &out.id, &out.contacts};
  for (int a = 0; a < kStateInts; ++a)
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
  if (wall < 0 || wall >= n_walls_) throw std::out_of_range("set_slot_open: no such wall");
  // Acts from the next force evaluation, as on the CPU.
  for (int r = 0; r < replicas_; ++r) walls_[static_cast<std::size_t>(r) * n_walls_ + wall].slot_open = open;
  walls_dev_.upload(walls_, stream_);
  SG_CUDA(cudaStreamSynchronize(stream_));
}

template <class Real>
void CudaBackend<Real>::relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) {
  if (index.empty()) return;
  std::vector<std::int32_t> idx(index.begin(), index.end());
  std::vector<Real> pos;
  for (const auto& p : position) pos.insert(pos.end(), {Real(p.x), Real(p.y), Real(p.z)});
  relocate_index_.upload_fit(idx, stream_);
  relocate_position_.upload_fit(pos, stream_);
  cuda::launch_relocate(grains(), relocate_index_.data(), relocate_position_.data(), static_cast<int>(idx.size()),
                        gravity_, wall_spring_.data(), n_walls_, replicas(), need_rebuild(),
                        stream_);  // their replicas rebuild at the next step
  SG_CUDA(cudaStreamSynchronize(stream_));
  host_copy_step_ = ~0ULL;
}

template <class Real>
void CudaBackend<Real>::remove_grains(const std::vector<char>& keep) {
  const ReplicaRemoval plan = plan_replica_removal(first_, keep);
  // Only the replicas that lost grains rebuild now, as each would alone; the others keep their rows,
  // whose partners move by their replica's shift. A rebuild that a command asked of one of them (a
  // relocation) stays due at the next step, as it would alone.
  SG_CUDA(cudaStreamSynchronize(stream_));
  std::vector<int> pending, now(replicas_), later(replicas_);
  rebuild_flags_.download(pending);
  int any_later = 0;
  for (int r = 0; r < replicas_; ++r) {
    now[r] = plan.lost[r], later[r] = pending[r] && !plan.lost[r];
    any_later |= later[r];
  }
  rebuild_flags_.upload(now, stream_);
  shift_dev_.upload(plan.shift, stream_);
  rebuild(&plan);
  shift_dev_.zero(stream_);
  rebuild_flags_.upload(later, stream_);
  SG_CUDA(cudaMemcpyAsync(need_rebuild(), &any_later, sizeof(int), cudaMemcpyHostToDevice, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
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
  if (replicas.empty()) throw std::invalid_argument("make_cuda_backend: no scene");
  std::string why;
  if (!cuda_device_usable(&why)) throw std::runtime_error("--backend cuda: not available: " + why);
  if (opt.cuda_device >= 0) {
    int count = 1;
    SG_CUDA(cudaGetDeviceCount(&count));
    SG_CUDA(cudaSetDevice(opt.cuda_device % count));
  }
  if (opt.precision == "double") return std::make_unique<CudaBackend<double>>(replicas, opt);
  if (opt.precision == "float" || opt.precision.empty()) return std::make_unique<CudaBackend<float>>(replicas, opt);
  throw std::runtime_error("--precision: \"" + opt.precision + "\" is not one of float, double");
}

}  // namespace sg
