// CudaBackend<Real>: owns the device state and sequences the kernels of a step.
#include "core/backend/cuda/cuda_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "core/backend/cuda/device_buffer.cuh"
#include "core/backend/cuda/kernels.cuh"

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

using cuda::DeviceBuffer;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Device arrays of one Verlet list.
template <class Real>
struct ListBuffers {
  int capacity = 0;
  DeviceBuffer<std::int32_t> count, partner, partner_id;
  DeviceBuffer<Vec3<Real>> spring;
  void allocate(int n, int cap) {
    capacity = cap;
    count.resize(n);
    partner.resize(static_cast<std::size_t>(n) * cap);
    partner_id.resize(static_cast<std::size_t>(n) * cap);
    spring.resize(static_cast<std::size_t>(n) * cap);
  }
  cuda::Neighbors<Real> view() {
    return {capacity, count.data(), partner.data(), partner_id.data(), spring.data()};
  }
};

template <class Real>
class CudaBackend final : public Backend {
 public:
  CudaBackend(const Scene& scene, const BackendOptions& opt);
  ~CudaBackend() override {
    cudaEventDestroy(start_);
    cudaEventDestroy(stop_);
    cudaFreeHost(host_flags_);
    cudaStreamDestroy(stream_);
  }

  std::string name() const override { return std::string("cuda-") + (sizeof(Real) == 4 ? "float" : "double"); }
  void advance(std::uint64_t steps) override;
  double time() const override { return time_; }
  std::size_t grain_count() const override { return static_cast<std::size_t>(n_); }
  void grains_below(double z, std::vector<std::size_t>& index, std::vector<double>& mass) override;
  double device_seconds() const override { return device_seconds_; }
  std::vector<std::pair<std::string, double>> phase_seconds() const override;
  ParticleView host_view() override;
  void set_slot_open(int wall, bool open) override;
  void relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) override;
  void remove_grains(const std::vector<char>& keep) override;
  BackendCounters counters() const override { return counters_; }

 private:
  cuda::Grains<Real> grains();
  void rebuild(const std::vector<std::int32_t>* keep_order);
  void compute_forces();
  int read_flag(int* device_flag);

  // Per-grain arrays, in this fixed order; gathered together on reorder.
  static constexpr int kReals = 20;  // x y z vx vy vz wx wy wz fx fy fz tx ty tz radius mass xr yr zr
  static constexpr int kInts = 3;    // material id contacts
  DeviceBuffer<Real> real_[kReals];
  DeviceBuffer<std::int32_t> int_[kInts];
  DeviceBuffer<std::uint8_t> reset_;
  DeviceBuffer<Vec3<Real>> wall_spring_;          // (n_walls x n)
  // Scratch of the reorder (see rebuild()).
  DeviceBuffer<Real> scratch_real_;
  DeviceBuffer<std::int32_t> scratch_int_;
  DeviceBuffer<std::uint8_t> scratch_u8_;
  DeviceBuffer<Vec3<Real>> scratch_wall_;
  ListBuffers<Real> list_, next_list_;
  bool have_list_ = false;

  // Neighbour-search scratch.
  DeviceBuffer<std::uint32_t> keys_, keys_sorted_;
  DeviceBuffer<std::int32_t> order_, order_sorted_, cell_start_, cell_end_;
  DeviceBuffer<unsigned char> temp_;
  DeviceBuffer<Real> bounds_;
  DeviceBuffer<int> flags_;  // [0] need rebuild, [1] largest overflowing partner count
  int* host_flags_ = nullptr;  // pinned mirror of flags_

  DeviceBuffer<PairMaterial<Real>> grain_pairs_, wall_pairs_;
  DeviceBuffer<Wall<Real>> walls_dev_;
  std::vector<Wall<Real>> walls_;

  int n_ = 0, n_materials_ = 0;
  Real dt_, skin_, max_radius_ = 0;
  Vec3<Real> gravity_;
  bool clamp_normal_;
  bool frictionless_ = false;  // scene has μ = 0 everywhere: the normal-only kernel runs
  double time_ = 0;
  double dt_seconds_ = 0;  // dt in double, for the clock
  bool force_rebuild_ = false;
  std::uint64_t host_copy_step_ = ~0ULL;
  ParticleState host_;
  BackendCounters counters_;
  cudaStream_t stream_ = nullptr;

  // Timing: advance() is bracketed by CUDA events. With SANDGLASS_PROFILE=1 the stream is also
  // synchronised after each phase and the phase's wall time added up (slower, but a true breakdown).
  cudaEvent_t start_ = nullptr, stop_ = nullptr;
  double device_seconds_ = 0;
  bool profile_ = false;
  enum Phase { kKickDrift, kRebuildCheck, kRebuild, kForces, kPhases };
  double phase_total_[kPhases] = {};
  std::chrono::steady_clock::time_point phase_start_;
  void phase_done(int phase);
  DeviceBuffer<std::int32_t> below_index_;
  DeviceBuffer<int> below_count_;
};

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
  std::vector<PairMaterial<Real>> gp(static_cast<std::size_t>(n_materials_) * n_materials_);
  for (int a = 0; a < n_materials_; ++a)
    for (int b = 0; b < n_materials_; ++b)
      gp[a * n_materials_ + b] = make_pair_material<Real>(scene.materials[a], scene.materials[b], scene.pair_e(a, b),
                                                          scene.pair_mu(a, b), scene.normal_model);
  grain_pairs_.upload(gp);
  for (const auto& w : scene.walls) {
    Wall<Real> d;
    d.kind = w.kind, d.origin = Vec3<Real>(w.origin), d.normal = Vec3<Real>(w.normal);
    d.axis_u = Vec3<Real>(w.axis_u), d.axis_v = Vec3<Real>(w.axis_v);
    d.half_u = static_cast<Real>(w.half_u), d.half_v = static_cast<Real>(w.half_v);
    d.slot_half_width = static_cast<Real>(w.slot_half_width), d.slot_open = w.slot_open, d.material = w.material;
    walls_.push_back(d);
  }
  walls_dev_.upload(walls_);
  std::vector<PairMaterial<Real>> wp(static_cast<std::size_t>(n_materials_) * walls_.size());
  for (int a = 0; a < n_materials_; ++a)
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const int b = walls_[w].material;
      wp[a * walls_.size() + w] = make_pair_material<Real>(scene.materials[a], scene.materials[b], scene.pair_e(a, b),
                                                           scene.pair_mu(a, b), scene.normal_model);
    }
  wall_pairs_.upload(wp);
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

// Sort the grains by cell (or, for a removal, keep `keep_order`'s grains in that order), gather every
// per-grain array into the new order and build the Verlet list, carrying springs by partner id.
template <class Real>
void CudaBackend<Real>::rebuild(const std::vector<std::int32_t>* keep_order) {
  const int old_n = n_;
  cudaStream_t s = stream_;
  // 1. The new order: given (removal), or by cell of the current positions.
  order_sorted_.resize(std::max(old_n, 1));
  if (keep_order) {
    n_ = static_cast<int>(keep_order->size());
    if (n_) SG_CUDA(cudaMemcpyAsync(order_sorted_.data(), keep_order->data(), n_ * sizeof(std::int32_t),
                                    cudaMemcpyHostToDevice, s));
  }
  // 2. Gather the per-grain arrays (from_n of them) into the order `order` (count of them).
  // Each array is gathered into a scratch buffer that then takes its place; the old storage becomes
  // the scratch of the next array, so no allocation happens unless the grain count changed.
  auto gather_all = [&](const std::int32_t* order, int from_n, int count) {
    for (auto& a : real_) {
      scratch_real_.resize(count);
      cuda::launch_gather(a.data(), scratch_real_.data(), order, count, 1, s);
      a.swap(scratch_real_);
    }
    for (auto& a : int_) {
      scratch_int_.resize(count);
      cuda::launch_gather(a.data(), scratch_int_.data(), order, count, 1, s);
      a.swap(scratch_int_);
    }
    scratch_u8_.resize(count);
    cuda::launch_gather(reset_.data(), scratch_u8_.data(), order, count, 1, s);
    reset_.swap(scratch_u8_);
    // Wall springs: row w of the array is at w * from_n; gather each row.
    scratch_wall_.resize(walls_.size() * count);
    for (std::size_t w = 0; w < walls_.size(); ++w)
      cuda::launch_gather(wall_spring_.data() + w * from_n, scratch_wall_.data() + w * count, order, count, 1, s);
    wall_spring_.swap(scratch_wall_);
  };

  // Bounding box → grid (cells no smaller than 2 r_max + skin, at most ~2n + 8 of them).
  auto make_grid = [&]() {
    cuda::CellGridGeometry grid{};
    std::size_t temp_bytes = 0;
    cuda::launch_bounds(grains(), bounds_.data(), nullptr, temp_bytes, s);
    if (temp_.size() < temp_bytes) temp_.resize(temp_bytes);
    temp_bytes = temp_.size();
    cuda::launch_bounds(grains(), bounds_.data(), temp_.data(), temp_bytes, s);
    Real b[6];
    SG_CUDA(cudaMemcpyAsync(b, bounds_.data(), sizeof b, cudaMemcpyDeviceToHost, s));
    SG_CUDA(cudaStreamSynchronize(s));
    if (n_ == 0) b[0] = b[1] = b[2] = b[3] = b[4] = b[5] = 0;
    const double ext[3] = {double(b[3] - b[0]), double(b[4] - b[1]), double(b[5] - b[2])};
    double cell = 2.0 * double(max_radius_) + double(skin_);
    const double max_cells = 2.0 * n_ + 8.0;
    auto cells_for = [&](double c) {
      return (std::floor(ext[0] / c) + 1) * (std::floor(ext[1] / c) + 1) * (std::floor(ext[2] / c) + 1);
    };
    while (cells_for(cell) > max_cells) cell *= 1.26;
    for (int a = 0; a < 3; ++a) {
      grid.origin[a] = static_cast<float>(b[a]);
      grid.dims[a] = static_cast<int>(std::floor(ext[a] / cell)) + 1;
    }
    grid.cell_size = static_cast<float>(cell);
    return grid;
  };

  if (keep_order) gather_all(order_sorted_.data(), old_n, n_);
  // After a removal the list's rows still follow the old numbering: the build maps them through
  // `map_to_old`, which composes the removal order with the cell sort below.
  std::vector<std::int32_t> removal_map;
  if (keep_order) removal_map = *keep_order;

  const cuda::CellGridGeometry grid = make_grid();
  const std::size_t cells = static_cast<std::size_t>(grid.dims[0]) * grid.dims[1] * grid.dims[2];
  int key_bits = 1;
  while ((std::size_t(1) << key_bits) < cells) ++key_bits;
  keys_.resize(std::max(n_, 1)), keys_sorted_.resize(std::max(n_, 1));
  order_.resize(std::max(n_, 1)), order_sorted_.resize(std::max(n_, 1));
  cuda::launch_cell_keys(grains(), grid, keys_.data(), order_.data(), s);
  std::size_t sort_bytes = 0;
  cuda::sort_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, key_bits, nullptr,
                     sort_bytes, s);
  if (temp_.size() < sort_bytes) temp_.resize(sort_bytes);
  sort_bytes = temp_.size();
  cuda::sort_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, key_bits,
                     temp_.data(), sort_bytes, s);
  gather_all(order_sorted_.data(), n_, n_);

  // Index of each new grain in the numbering of the current list.
  DeviceBuffer<std::int32_t> to_old;
  const std::int32_t* map = order_sorted_.data();
  if (keep_order) {
    to_old.upload(removal_map);
    DeviceBuffer<std::int32_t> composed(std::max(n_, 1));
    cuda::launch_gather(to_old.data(), composed.data(), order_sorted_.data(), n_, 1, s);
    to_old.swap(composed);
    SG_CUDA(cudaStreamSynchronize(s));
    map = to_old.data();
  }

  cell_start_.resize(cells), cell_end_.resize(cells);
  SG_CUDA(cudaMemsetAsync(cell_start_.data(), 0xff, cells * sizeof(std::int32_t), s));
  SG_CUDA(cudaMemsetAsync(cell_end_.data(), 0, cells * sizeof(std::int32_t), s));
  cuda::launch_cell_ranges(keys_sorted_.data(), n_, cell_start_.data(), cell_end_.data(), s);

  // Build; on overflow grow the capacity and build again (the old list is untouched until the swap).
  int capacity = std::max(list_.capacity, 16);
  for (;;) {
    if (next_list_.capacity != capacity || next_list_.count.size() != static_cast<std::size_t>(std::max(n_, 1)))
      next_list_.allocate(std::max(n_, 1), capacity);
    SG_CUDA(cudaMemsetAsync(flags_.data() + 1, 0, sizeof(int), s));
    cuda::launch_build_list(grains(), grid, cell_start_.data(), cell_end_.data(), skin_, list_.view(), old_n,
                            have_list_ ? map : nullptr, next_list_.view(), flags_.data() + 1, s);
    const int overflow = read_flag(flags_.data() + 1);
    if (overflow <= capacity) break;
    capacity = overflow + overflow / 4 + 4;
  }
  std::swap(list_, next_list_);
  have_list_ = true;
  for (int a = 0; a < 3; ++a)  // reference positions for the displacement check
    SG_CUDA(cudaMemcpyAsync(real_[17 + a].data(), real_[a].data(), n_ * sizeof(Real), cudaMemcpyDeviceToDevice, s));
  reset_.zero(s);
  SG_CUDA(cudaMemsetAsync(flags_.data(), 0, sizeof(int), s));
  force_rebuild_ = false;
  ++counters_.neighbor_rebuilds;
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

}  // namespace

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
