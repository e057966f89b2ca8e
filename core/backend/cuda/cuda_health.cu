// CudaBackend<Real>'s stability check and checkpoint: the check runs on the device and copies back
// one small result; the last good state is kept as a device-to-device copy, downloaded only when a
// run fails.
#include "core/backend/cuda/cuda_backend_impl.cuh"

namespace sg::cuda_detail {

template <class Real>
HealthReport CudaBackend<Real>::check_health(const HealthLimits& limits) {
  cuda::HealthParams p;
  p.lo = limits.domain_lo, p.hi = limits.domain_hi, p.max_speed = limits.max_speed;
  p.max_overlap_fraction = limits.max_overlap_fraction;
  health_walls_.upload(limits.walls);
  p.walls = health_walls_.data(), p.n_walls = static_cast<int>(limits.walls.size());
  p.gravity = limits.gravity;
  const int blocks = cuda::reduction_blocks(n_);
  partial_.resize(4 * static_cast<std::size_t>(blocks));
  health_keys_.resize(blocks);
  health_scratch_.resize(1);
  health_result_.resize(1);
  cuda::launch_health(grains(), list_.view(), p, partial_.data(), health_keys_.data(), health_scratch_.data(),
                      health_result_.data(), stream_);
  cuda::HealthResult r;
  SG_CUDA(cudaMemcpyAsync(&r, health_result_.data(), sizeof r, cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));

  HealthReport rep;
  rep.kinetic_energy = r.sums[0], rep.potential_energy = r.sums[1], rep.total_mass = r.sums[2];
  if (r.fastest >= 0) {
    rep.fastest_id = r.id[1], rep.fastest_speed = std::sqrt(r.sums[3]);
    rep.fastest_position = Vec3<double>{r.position[1][0], r.position[1][1], r.position[1][2]};
  }
  if (r.bad >= 0) {
    rep.issue = static_cast<HealthIssue>(r.issue);
    rep.grain_id = r.id[0], rep.other_id = r.other;
    rep.value = r.value, rep.limit = r.limit;
    rep.position = Vec3<double>{r.position[0][0], r.position[0][1], r.position[0][2]};
  }
  return rep;
}

template <class Real>
void CudaBackend<Real>::keep_checkpoint() {
  checkpoint_reals_.resize(reals_.size());
  checkpoint_ints_.resize(ints_.size());
  if (reals_.size())
    SG_CUDA(cudaMemcpyAsync(checkpoint_reals_.data(), reals_.data(), reals_.size() * sizeof(Real),
                            cudaMemcpyDeviceToDevice, stream_));
  if (ints_.size())
    SG_CUDA(cudaMemcpyAsync(checkpoint_ints_.data(), ints_.data(), ints_.size() * sizeof(std::int32_t),
                            cudaMemcpyDeviceToDevice, stream_));
  checkpoint_n_ = n_;
  have_checkpoint_ = true;
}

template <class Real>
ParticleView CudaBackend<Real>::checkpoint_view() {
  if (!have_checkpoint_) return ParticleView{};
  SG_CUDA(cudaStreamSynchronize(stream_));
  download_state(checkpoint_reals_, checkpoint_ints_, checkpoint_n_, checkpoint_host_);
  return make_host_view(checkpoint_host_);
}

#define SG_HEALTH_MEMBERS(R)                                                \
  template HealthReport CudaBackend<R>::check_health(const HealthLimits&); \
  template void CudaBackend<R>::keep_checkpoint();                          \
  template ParticleView CudaBackend<R>::checkpoint_view();
SG_HEALTH_MEMBERS(float)
SG_HEALTH_MEMBERS(double)
#undef SG_HEALTH_MEMBERS

}  // namespace sg::cuda_detail
