// CudaBackend<Real>: the CUDA backend's class, shared by its .cu drivers: cuda_backend.cu (set-up,
// stepping, commands), cuda_rebuild.cu (neighbour rebuild and reorder), cuda_step_graph.cu,
// cuda_sampling.cu, cuda_health.cu and cuda_backend_state.cu (checkpoints). Included only by those.
//
// It holds one or more replicas of a scene (make_backend with several scenes): replica r's grains are
// [first_[r], first_[r + 1]) of every per-grain array, each grain knows its replica (a row of ints_),
// and every kernel launch works on the grains of all replicas at once, each grain with its replica's
// walls, plane, skin, trigger and grid. A replica's list is rebuilt only when one of its own grains
// passed its trigger (or a command asks), exactly when and how it would be alone, so that replica r
// gives the bits of its scene run alone (ARCHITECTURE.md, "Replicas").
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "core/backend/cuda/cuda_backend.h"
#include "core/backend/cuda/device_buffer.cuh"
#include "core/backend/cuda/kernels.cuh"
#include "core/backend/replica_layout.h"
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

// The chunks of a reduction over segments of the grains (replica_layout.h's ReductionChunks), on the
// device.
struct SegmentTable {
  int segments = 0, chunks = 0;
  DeviceBuffer<std::int32_t> begin, segment, first_chunk;
  void upload(const ReductionChunks& c, cudaStream_t s) {
    segments = static_cast<int>(c.first_chunk.size()) - 1, chunks = c.chunks();
    begin.upload(c.begin, s), segment.upload(c.segment, s), first_chunk.upload(c.first_chunk, s);
  }
  cuda::Segments view() const { return {segments, chunks, begin.data(), segment.data(), first_chunk.data()}; }
};

template <class Real>
class CudaBackend final : public Backend {
 public:
  // One replica per scene (they share materials, time step, gravity, physics switches and the number
  // of walls; grains and wall geometry may differ). Throws std::invalid_argument naming the replica
  // that cannot share the run.
  CudaBackend(const std::vector<Scene>& replicas, const BackendOptions& opt);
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
  // With several replicas: false (the caller samples the host view's slices).
  using Backend::sample_fields;
  bool sample_fields(const std::vector<FieldGridParams>& grids, Vec3d gravity,
                     const std::vector<double>& epsilons) override;
  bool take_field_sums(std::vector<double>& sums, double& snapshots) override;
  // Over all grains of all replicas against one set of limits (the first failure: lowest replica, then
  // lowest index; sums over all); replicas whose walls differ want check_replica_health.
  HealthReport check_health(const HealthLimits& limits) override;
  // Each replica on the device against its own limits, one copy back.
  std::vector<HealthReport> check_replica_health(const std::vector<HealthLimits>& limits,
                                                 const std::vector<char>& active) override;
  // Each replica's totals on the device (a segmented fixed-order reduction: each replica's sums have
  // the bits of its totals alone), one copy back.
  std::vector<StateTotals> replica_totals(const std::vector<double>& z_level) override;
  int replica_count() const override { return replicas_; }
  std::size_t replica_first(int r) const override;
  void keep_checkpoint() override;
  ParticleView checkpoint_view() override;
  double device_seconds() const override { return device_seconds_; }
  std::vector<std::pair<std::string, double>> phase_seconds() const override;
  ParticleView host_view() override;
  ResidentView resident_view() override;
  // Every replica's wall `wall` (replicas share their walls' numbering).
  void set_slot_open(int wall, bool open) override;
  void relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) override;
  // Only replicas that lose grains rebuild their lists (as they would alone); the others keep theirs.
  void remove_grains(const std::vector<char>& keep) override;
  BackendCounters counters() const override { return counters_; }
  bool uses_graph() const { return use_graph_; }
  // Checkpoints (cuda_backend_state.cu): the device state as it is, downloaded; a restore uploads it
  // and captures the step graph again.
  bool writes_checkpoints() const override { return true; }
  void save_state(ByteWriter& out) override;
  void restore_state(ByteReader& in, bool grains_only) override;

 private:
  cuda::Grains<Real> grains();
  cuda::Replicas<Real> replicas();
  Real* real(int row) { return reals_.data() + static_cast<std::size_t>(row) * n_; }
  // Replica r's grains are [first[r], first[r + 1]) (set-up, removal): the device copy, the reductions'
  // chunk tables, and size_scratch().
  void set_layout(const std::vector<std::size_t>& first);
  // Size every scratch array, the cell arrays and the CUB temporary storage for n_ grains in first_'s
  // replicas, so that a rebuild allocates nothing (required inside a CUDA graph).
  void size_scratch();
  // The neighbour rebuild of the flagged replicas as device work only (no host sync, no allocation,
  // fixed pointers): the cell sort, the gather of their per-grain arrays into cell order, cell ranges,
  // the list build into next_list_ and, with copy = kCopyList, its copy into list_ (with kNoCopy the
  // other replicas' rows are copied into next_list_ too). `pre_map` (device, may be null) maps the
  // current grains to the rows of list_ (old_n of them) when a removal reordered them first. Returns
  // the row map it used (device).
  const std::int32_t* rebuild_device(const std::int32_t* pre_map, int old_n, int copy);
  // A rebuild driven from the host (between steps or in the stepwise path), of the replicas whose
  // flag is raised: rebuild_device, then grow the list if it overflowed (see finish_overflowed_rebuild).
  // With `removal`, its kept grains first (the caller flags the replicas that lost grains; the others'
  // rows are kept, shifted by shift_dev_).
  void rebuild(const ReplicaRemoval* removal);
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
  static constexpr int kInts = 4;         // material id contacts replica
  static constexpr int kStateInts = 3;    // the rows up to contacts: the state a host view holds
  static constexpr int kReplicaRow = 3;   // the replica of each grain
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

  // Neighbour-search scratch. max_cells_: replica_cell_cap() of the replicas (2n + 8 for one).
  DeviceBuffer<std::uint32_t> keys_, keys_sorted_;
  DeviceBuffer<std::int32_t> order_, order_sorted_, cell_start_, cell_end_, composed_map_;
  DeviceBuffer<unsigned char> sort_temp_;
  std::size_t sort_temp_bytes_ = 0;
  int key_bits_ = 1, max_cells_ = 0;
  // The flagged replicas' segments of the sort, and the bits of a replica's local cell keys.
  bool segmented_sort_ = true;  // SANDGLASS_CUDA_SORT=global: the one sort of all grains instead
  DeviceBuffer<int> segment_begin_, segment_end_;
  int local_key_bits_ = 1;
  DeviceBuffer<GridGeometry> grid_;          // each replica's grid  (replicas)
  DeviceBuffer<unsigned long long> bounds_;  // each replica's bounding box as ordered keys  (6 x replicas)

  // The replicas (one for the backend of one scene).
  int replicas_ = 1;
  std::vector<std::size_t> first_;              // first grain of each replica; first_[replicas_] = n_  (replicas + 1)
  std::vector<cuda::ReplicaPart<Real>> parts_;  // skin, trigger, largest radius, plane  (replicas)
  DeviceBuffer<std::int32_t> first_dev_;        // first_ on the device  (replicas + 1)
  DeviceBuffer<cuda::ReplicaPart<Real>> parts_dev_;
  DeviceBuffer<int> rebuild_flags_;           // 1: the replica rebuilds at the next rebuild  (replicas)
  DeviceBuffer<std::int32_t> shift_dev_;      // a removal's index shift of each replica's kept rows, else 0
  SegmentTable replica_chunks_, all_chunks_;  // reductions per replica, and over all grains
  bool rebuild_all_ = false;                  // SANDGLASS_CUDA_REBUILD=all: every replica rebuilds when one must
  // The control words the kernels set and the host reads (read_flags), one struct on the device and
  // its pinned mirror on the host.
  struct ControlWords {
    int need_rebuild;               // some replica's rebuild flag is raised (a grain passed its trigger, a command)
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

  DeviceBuffer<PairMaterial<Real>> grain_pairs_;
  DeviceBuffer<PairMaterial<Real>> wall_pairs_;  // [(replica * n_materials + grain material) * n_walls + wall]
  DeviceBuffer<Wall<Real>> walls_dev_;           // [replica * n_walls + wall]
  std::vector<Wall<Real>> walls_;                // the same on the host

  int n_ = 0, n_materials_ = 0, n_walls_ = 0;  // n_walls_: each replica's
  Real dt_;
  Vec3<Real> gravity_;
  bool clamp_normal_;
  // The compiled variant of the step kernels the scene runs (the CPU backend's switches): no friction,
  // no spin (rotation off or μ = 0), in a plane; all off with BackendOptions::specialise = false,
  // except `rotation`, which every variant honours.
  StepVariant variant_;
  double time_ = 0;
  double dt_seconds_ = 0;  // dt in double, for the clock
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
  // Indices of the grains that `flag` flags (it writes the flags and 0 … n − 1), in ascending order, with
  // the per-grain rows of each (first, count) range of `row_ranges` gathered for them, one after
  // another (values[r * k + j] for the j-th index and the r-th row gathered).
  template <class Flag>
  void select_grains(Flag&& flag, const std::vector<std::pair<int, int>>& row_ranges, std::vector<std::int32_t>& index,
                     std::vector<Real>& values);
  DeviceBuffer<std::uint8_t> select_flags_, select_temp_;
  DeviceBuffer<std::int32_t> select_iota_;
  DeviceBuffer<std::int32_t> select_index_, relocate_index_;  // relocate_grains' indices and spots
  DeviceBuffer<Real> relocate_position_;
  DeviceBuffer<int> select_count_;
  DeviceBuffer<Real> select_values_;
  DeviceBuffer<double> partial_, totals_out_, levels_;
  // The totals of each segment of `table`, z_level[s] its level.
  std::vector<StateTotals> segment_totals(const SegmentTable& table, const std::vector<double>& z_level);
  DeviceBuffer<double> field_sums_, field_eps_;
  // The grids of the field sample, one per replica, and where each replica's cells start in field_sums_
  // (and their host copies: uploaded again only when they change).
  DeviceBuffer<FieldGridParams> field_grids_;
  DeviceBuffer<std::uint32_t> field_first_;
  std::vector<FieldGridParams> field_grids_host_;
  std::vector<std::uint32_t> field_first_host_;
  std::vector<double> field_eps_host_;
  // The field sample's sort by cell (cuda::FieldSortBuffers), sized for the most grains seen.
  DeviceBuffer<std::uint32_t> field_keys_, field_keys_sorted_;
  DeviceBuffer<std::int32_t> field_order_, field_order_sorted_;
  DeviceBuffer<unsigned char> field_sort_temp_;
  double field_snapshots_ = 0;
  DeviceBuffer<GrainInstance> instances_;  // host-space pack_instances goes through here
  // Stability check (cuda_health.cu) and the last good state, kept on the device.
  // The check of each segment of `table` against limits[s]; segments whose active flag is 0 get an
  // empty report.
  std::vector<HealthReport> segment_health(const SegmentTable& table, const std::vector<HealthLimits>& limits,
                                           const std::vector<char>& active);
  DeviceBuffer<Wall<double>> health_walls_;
  DeviceBuffer<cuda::HealthParams> health_params_;
  DeviceBuffer<unsigned long long> health_keys_;
  DeviceBuffer<int> health_scratch_;
  DeviceBuffer<cuda::HealthResult> health_result_;
  DeviceBuffer<Real> checkpoint_reals_;
  DeviceBuffer<std::int32_t> checkpoint_ints_;
  int checkpoint_n_ = 0;
  bool have_checkpoint_ = false;
  ParticleState checkpoint_host_;
  // Rows of `reals` and `ints` (n grains each) into a host state.
  // (The first kStateReals rows of `reals` and kStateInts of `ints` are the state a host view holds.)
  static void download_state(const DeviceBuffer<Real>& reals, const DeviceBuffer<std::int32_t>& ints, int n,
                             ParticleState& out);
};

}  // namespace cuda_detail
}  // namespace sg
