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
  Real** r[kReals] = {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx,
                      &g.fy, &g.fz, &g.tx, &g.ty, &g.tz, &g.radius, &g.mass, &g.x_ref, &g.y_ref, &g.z_ref};
  for (int a = 0; a < kReals; ++a) *r[a] = real_[a].data();
  g.material = int_[0].data(), g.id = int_[1].data(), g.contacts = int_[2].data();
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
  SG_CUDA(cudaMallocHost(reinterpret_cast<void**>(&host_flags_), 2 * sizeof(int)));
  // Upload the grains.
  std::vector<Real> h[kReals];
  std::vector<std::int32_t> hi[kInts];
  for (auto& v : h) v.resize(n_);
  for (auto& v : hi) v.resize(n_);
  double dmax = 0;
  for (int i = 0; i < n_; ++i) {
    const ExplicitGrain& gr = scene.grains[i];
    const double m = scene.materials[gr.material].density * 4.0 / 3.0 * kPi * gr.radius * gr.radius * gr.radius;
    const double vals[kReals] = {gr.position.x, gr.position.y, gr.position.z, gr.velocity.x, gr.velocity.y,
                                 gr.velocity.z, gr.angular_velocity.x, gr.angular_velocity.y, gr.angular_velocity.z,
                                 m * scene.gravity.x, m * scene.gravity.y, m * scene.gravity.z, 0, 0, 0, gr.radius, m,
                                 gr.position.x, gr.position.y, gr.position.z};
    for (int a = 0; a < kReals; ++a) h[a][i] = static_cast<Real>(vals[a]);
    hi[0][i] = gr.material, hi[1][i] = i, hi[2][i] = 0;
    dmax = std::max(dmax, 2.0 * gr.radius);
  }
  for (int a = 0; a < kReals; ++a) real_[a].upload(h[a]);
  for (int a = 0; a < kInts; ++a) int_[a].upload(hi[a]);
  reset_.resize(n_);
  reset_.zero(stream_);
  max_radius_ = static_cast<Real>(0.5 * dmax);
  skin_ = static_cast<Real>(scene.neighbor_skin * dmax);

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
  frictionless_ = opt.specialise && scene_is_frictionless(scene);
  wall_spring_.resize(walls_.size() * n_);
  wall_spring_.zero(stream_);
  bounds_.resize(6);
  flags_.resize(2);
  flags_.zero(stream_);
  rebuild(nullptr);
  compute_forces();
  SG_CUDA(cudaStreamSynchronize(stream_));
}

template <class Real>
int CudaBackend<Real>::read_flag(int* device_flag) {
  SG_CUDA(cudaMemcpyAsync(host_flags_, device_flag, sizeof(int), cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
  return host_flags_[0];
}

template <class Real>
void CudaBackend<Real>::compute_forces() {
  cuda::ForceParams<Real> p;
  p.gravity = gravity_, p.dt = dt_, p.clamp_normal = clamp_normal_;
  p.n_materials = n_materials_, p.grain_pairs = grain_pairs_.data();
  p.n_walls = static_cast<int>(walls_.size()), p.walls = walls_dev_.data(), p.wall_pairs = wall_pairs_.data();
  p.wall_spring = wall_spring_.data();
  p.frictionless = frictionless_;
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
  return {{"kick+drift", phase_total_[kKickDrift]}, {"rebuild check (flag to host)", phase_total_[kRebuildCheck]},
          {"neighbour rebuild (sort, reorder, list)", phase_total_[kRebuild]}, {"forces", phase_total_[kForces]}};
}

template <class Real>
void CudaBackend<Real>::advance(std::uint64_t steps) {
  if (steps == 0) return;
  const Real half = Real(0.5) * dt_;
  SG_CUDA(cudaEventRecord(start_, stream_));
  phase_start_ = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < steps; ++k) {
    // The closing half kick of the previous step and the opening one of this step share one force.
    cuda::launch_kick_drift(grains(), k == 0 ? half : dt_, dt_, Real(0.5) * skin_, flags_.data(), stream_);
    phase_done(kKickDrift);
    const bool rebuild_due = force_rebuild_ || read_flag(flags_.data());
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
  cuda::launch_kick_drift(grains(), half, Real(0), skin_, flags_.data(), stream_);
  phase_done(kKickDrift);
  SG_CUDA(cudaEventRecord(stop_, stream_));
  SG_CUDA(cudaEventSynchronize(stop_));
  float ms = 0;
  SG_CUDA(cudaEventElapsedTime(&ms, start_, stop_));
  device_seconds_ += 1e-3 * ms;
}

template <class Real>
void CudaBackend<Real>::grains_below(double z, std::vector<std::size_t>& index, std::vector<double>& mass) {
  index.clear(), mass.clear();
  below_index_.resize(std::max(n_, 1));
  below_count_.resize(1);
  below_count_.zero(stream_);
  cuda::launch_find_below(grains(), static_cast<Real>(z), below_index_.data(), below_count_.data(), stream_);
  const int k = read_flag(below_count_.data());
  if (k == 0) return;
  std::vector<std::int32_t> idx(k);
  SG_CUDA(cudaMemcpy(idx.data(), below_index_.data(), k * sizeof(std::int32_t), cudaMemcpyDeviceToHost));
  std::sort(idx.begin(), idx.end());  // the device found them in no particular order
  for (std::int32_t i : idx) {
    Real m;
    SG_CUDA(cudaMemcpy(&m, real_[16].data() + i, sizeof(Real), cudaMemcpyDeviceToHost));
    index.push_back(static_cast<std::size_t>(i));
    mass.push_back(static_cast<double>(m));
  }
}

template <class Real>
ParticleView CudaBackend<Real>::host_view() {
  // One download per state: repeated views between steps reuse it.
  if (host_copy_step_ != counters_.steps || host_.size() != static_cast<std::size_t>(n_)) {
    SG_CUDA(cudaStreamSynchronize(stream_));
    host_.resize(n_);
    std::vector<double>* dst[17] = {&host_.x,  &host_.y,  &host_.z,  &host_.vx, &host_.vy,     &host_.vz,
                                    &host_.wx, &host_.wy, &host_.wz, &host_.fx, &host_.fy,     &host_.fz,
                                    &host_.tx, &host_.ty, &host_.tz, &host_.radius, &host_.mass};
    std::vector<Real> tmp;
    for (int a = 0; a < 17; ++a) {
      real_[a].download(tmp);
      std::copy(tmp.begin(), tmp.end(), dst[a]->begin());
    }
    int_[0].download(host_.material);
    int_[1].download(host_.id);
    int_[2].download(host_.contacts);
    host_copy_step_ = counters_.steps;
  }
  return make_host_view(host_);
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
  cuda::launch_relocate(grains(), didx.data(), dpos.data(), static_cast<int>(idx.size()), gravity_,
                        wall_spring_.data(), static_cast<int>(walls_.size()), stream_);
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
  return std::string(p.name) + ", " + std::to_string(p.totalGlobalMem >> 30) + " GiB, sm_" +
         std::to_string(p.major) + std::to_string(p.minor) + ", " + std::to_string(p.multiProcessorCount) + " SMs";
}

std::unique_ptr<Backend> make_cuda_backend(const Scene& scene, const BackendOptions& opt) {
  std::string why;
  if (!cuda_device_usable(&why)) throw std::runtime_error("--backend cuda: not available: " + why);
  if (opt.precision == "double") return std::make_unique<CudaBackend<double>>(scene, opt);
  if (opt.precision == "float" || opt.precision.empty()) return std::make_unique<CudaBackend<float>>(scene, opt);
  throw std::runtime_error("--precision: \"" + opt.precision + "\" is not one of float, double");
}

}  // namespace sg
