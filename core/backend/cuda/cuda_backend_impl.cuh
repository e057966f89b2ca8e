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

namespace sg {

using cuda::DeviceBuffer;

namespace cuda_detail {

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


}  // namespace cuda_detail
}  // namespace sg
