// CudaBackend<Real>: the CUDA backend's class, shared by cuda_backend.cu (set-up, stepping, commands)
// and cuda_rebuild.cu (neighbour rebuild and reorder). Included only by those two files.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "core/backend/cuda/cuda_backend.h"
#include "core/backend/cuda/device_buffer.cuh"
#include "core/backend/cuda/kernels.cuh"
#include "core/physics/sphere.h"

namespace sg {

using cuda::DeviceBuffer;

namespace cuda_detail {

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
  cuda::Neighbors<Real> view() { return {capacity, count.data(), partner.data(), partner_id.data(), spring.data()}; }
};

template <class Real>
class CudaBackend final : public Backend {
 public:
  CudaBackend(const Scene& scene, const BackendOptions& opt);
  ~CudaBackend() override {
    release_graph();
    cudaEventDestroy(start_);
    cudaEventDestroy(stop_);
    cudaFreeHost(host_control_);
    cudaFreeHost(staged_steps_);
    cudaStreamDestroy(stream_);
  }

  std::string name() const override { return std::string("cuda-") + (sizeof(Real) == 4 ? "float" : "double"); }
  void advance(std::uint64_t steps) override;
  double time() const override { return time_; }
  std::size_t grain_count() const override { return static_cast<std::size_t>(n_); }
  GrainSelection grains_below(double z) override;
  void pack_instances(GrainInstance* dst, MemorySpace space, Vec3d gravity) override;
  StateTotals totals(double z_level) override;
  TopLayer top_layer(double level) override;
  bool sample_fields(const FieldGridParams& grid, Vec3d gravity, const std::vector<double>& epsilons) override;
  bool take_field_sums(std::vector<double>& sums, double& snapshots) override;
  HealthReport check_health(const HealthLimits& limits) override;
  void keep_checkpoint() override;
  ParticleView checkpoint_view() override;
  double device_seconds() const override { return device_seconds_; }
  std::vector<std::pair<std::string, double>> phase_seconds() const override;
  ParticleView host_view() override;
  ResidentView resident_view() override;
  void set_slot_open(int wall, bool open) override;
  void relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) override;
  void remove_grains(const std::vector<char>& keep) override;
  BackendCounters counters() const override { return counters_; }
  bool uses_graph() const { return use_graph_; }

 private:
  cuda::Grains<Real> grains();
  Real* real(int row) { return reals_.data() + static_cast<std::size_t>(row) * n_; }
  // Size every scratch array, the cell arrays and the CUB temporary storage for n_ grains, so that a
  // rebuild allocates nothing (required inside a CUDA graph).
  void size_scratch();
  // The neighbour rebuild as device work only (no host sync, no allocation, fixed pointers): the cell
  // sort, the gather of every per-grain array into cell order, cell ranges, the list build into
  // next_list_ and, with copy = kCopyList, its copy into list_. `pre_map` (device, may be null) maps
  // the current grains to the rows of list_ (old_n of them) when a removal reordered them first.
  // Returns the row map it used (device).
  const std::int32_t* rebuild_device(const std::int32_t* pre_map, int old_n, int copy);
  // A rebuild driven from the host (between steps or in the stepwise path): rebuild_device, then
  // grow the list if it overflowed (see finish_overflowed_rebuild).
  void rebuild(const std::vector<std::int32_t>* keep_order);
  // After a build that overflowed (*poisoned): grow next_list_, build again from list_ until it
  // fits, make it list_. `map`: the list_ row of each grain.
  void finish_overflowed_rebuild(const std::int32_t* map, int old_n);
  void compute_forces(const int* poisoned = nullptr);
  int read_flag(int* device_flag);
  // Copy the control words to host_control_ (synchronises) and add new device rebuilds to counters_.
  void read_flags();
  // half_kicks half kicks of dt/2 (1: the opening or closing one of advance(); 2: the closing one of a
  // step and the opening one of the next), then the drift by drift_dt (0: none).
  void kick_drift(int half_kicks, Real drift_dt);
  // One step with the rebuild decided on the host (one 4-byte read back): the path of the first step
  // of each advance(), of SANDGLASS_CUDA_GRAPH=0, profiling and debug mode.
  void host_step(int half_kicks);
  // Run up to `steps` full steps in the captured graph; returns how many are left (> 0 only after a
  // list overflow, which it has repaired).
  std::uint64_t graph_steps(std::uint64_t steps);
  void capture_graph();
  void release_graph();

  // Per-grain arrays, rows of n_ in one allocation each, gathered together on reorder.
  static constexpr int kReals = 20;       // x y z vx vy vz wx wy wz fx fy fz tx ty tz radius mass xr yr zr
  static constexpr int kStateReals = 17;  // the rows up to mass: the state a host view holds
  static constexpr int kInts = 3;         // material id contacts
  DeviceBuffer<Real> reals_;              // (kReals x n)
  DeviceBuffer<std::int32_t> ints_;       // (kInts x n)
  DeviceBuffer<std::uint8_t> reset_;      // (n)
  DeviceBuffer<Vec3<Real>> wall_spring_;  // (n_walls x n)
  // Scratch of the reorder: the gather writes here and is copied back, so that pointers never change.
  DeviceBuffer<Real> scratch_real_;
  DeviceBuffer<std::int32_t> scratch_int_;
  DeviceBuffer<std::uint8_t> scratch_u8_;
  DeviceBuffer<Vec3<Real>> scratch_wall_;
  ListBuffers<Real> list_, next_list_;
  bool have_list_ = false;

  // Neighbour-search scratch.
  DeviceBuffer<std::uint32_t> keys_, keys_sorted_;
  DeviceBuffer<std::int32_t> order_, order_sorted_, cell_start_, cell_end_, composed_map_;
  DeviceBuffer<unsigned char> bounds_temp_, sort_temp_;
  std::size_t bounds_temp_bytes_ = 0, sort_temp_bytes_ = 0;
  int key_bits_ = 1, max_cells_ = 0;
  DeviceBuffer<GridGeometry> grid_;
  DeviceBuffer<Real> bounds_;
  // The control words the kernels set and the host reads (read_flags), one struct on the device and
  // its pinned mirror on the host.
  struct ControlWords {
    int need_rebuild;               // a grain moved more than the trigger since the last rebuild
    int max_count;                  // the largest partner count of a list build that overflowed
    int poisoned;                   // a build overflowed inside the graph: the step was not done
    unsigned rebuilds;              // rebuilds done on the device
    unsigned long long steps_left;  // steps the graph's WHILE loop still has to do
  };
  DeviceBuffer<ControlWords> control_;          // (1)
  ControlWords* host_control_ = nullptr;        // pinned mirror of control_, valid after read_flags()
  unsigned long long* staged_steps_ = nullptr;  // pinned: the steps of the next graph launch
  DeviceBuffer<std::int32_t> removal_map_;      // a removal's kept grains (old indices), in order
  int* need_rebuild() { return &control_.data()->need_rebuild; }
  int* max_count() { return &control_.data()->max_count; }
  int* poisoned() { return &control_.data()->poisoned; }
  unsigned* rebuild_count() { return &control_.data()->rebuilds; }
  unsigned long long* steps_left() { return &control_.data()->steps_left; }
  unsigned rebuilds_seen_ = 0;  // device rebuild count already added to counters_

  // The step graph: WHILE(steps left) { kick+drift; IF(rebuild needed) {rebuild}; forces }. Captured
  // for a fixed set of buffers: layout_ changes whenever a buffer is reallocated, and the graph is
  // captured again when it no longer matches.
  bool use_graph_ = true;
  bool tight_list_ = false;  // BackendOptions::tight_list
  cudaGraphExec_t graph_exec_ = nullptr;
  std::uint64_t layout_ = 0, graph_layout_ = ~0ULL;

  DeviceBuffer<PairMaterial<Real>> grain_pairs_, wall_pairs_;
  DeviceBuffer<Wall<Real>> walls_dev_;
  std::vector<Wall<Real>> walls_;

  int n_ = 0, n_materials_ = 0;
  Real dt_, skin_, max_radius_ = 0;
  Real trigger_ = 0;  // rebuild once a grain moved more than this since the last rebuild, m
  Vec3<Real> gravity_;
  bool clamp_normal_;
  // The compiled variant of the step kernels the scene runs (the CPU backend's switches): no friction,
  // no spin (rotation off or μ = 0), in a plane; all off with BackendOptions::specialise = false,
  // except `rotation`, which every variant honours.
  StepVariant variant_;
  Real plane_y_ = 0;  // a 2D scene's plane (every grain's y), m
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
  // Sampling (cuda_sampling.cu): selections, reductions, field sums kept on the device.
  // Indices of the grains `find` selects, sorted, with `rows` consecutive per-grain rows from `first_row`
  // gathered for them (values[r * k + j] for the j-th index).
  template <class Find>
  void select_grains(Find&& find, int first_row, int rows, std::vector<std::int32_t>& index, std::vector<Real>& values);
  DeviceBuffer<std::int32_t> select_index_;
  DeviceBuffer<int> select_count_;
  DeviceBuffer<Real> select_values_;
  DeviceBuffer<double> partial_, totals_out_;
  DeviceBuffer<double> field_sums_, field_eps_;
  double field_snapshots_ = 0;
  DeviceBuffer<GrainInstance> instances_;  // host-space pack_instances goes through here
  // Stability check (cuda_health.cu) and the last good state, kept on the device.
  DeviceBuffer<Wall<double>> health_walls_;
  DeviceBuffer<unsigned long long> health_keys_;
  DeviceBuffer<int> health_scratch_;
  DeviceBuffer<cuda::HealthResult> health_result_;
  DeviceBuffer<Real> checkpoint_reals_;
  DeviceBuffer<std::int32_t> checkpoint_ints_;
  int checkpoint_n_ = 0;
  bool have_checkpoint_ = false;
  ParticleState checkpoint_host_;
  // Rows of `reals` and `ints` (n grains each) into a host state.
  // (The first kStateReals rows of `reals` are the state a host view holds: x … mass.)
  static void download_state(const DeviceBuffer<Real>& reals, const DeviceBuffer<std::int32_t>& ints, int n,
                             ParticleState& out);
};

}  // namespace cuda_detail
}  // namespace sg
