// CudaBackend<Real>'s stability check and checkpoint: the check runs on the device, over all grains
// or each replica against its own limits, and copies back one small result per segment; the last good
// state is kept as a device-to-device copy, downloaded only when a run fails.
#include "core/backend/cuda/cuda_backend_impl.cuh"

namespace sg::cuda_detail {

template <class Real>
std::vector<HealthReport> CudaBackend<Real>::segment_health(const SegmentTable& table,
                                                            const std::vector<HealthLimits>& limits,
                                                            const std::vector<char>& active) {
  const int segments = table.segments;
  // Every segment's walls one after another, then its limits pointing at its own.
  std::vector<Wall<double>> walls;
  std::vector<std::size_t> walls_at;
  for (const HealthLimits& lim : limits) {
    walls_at.push_back(walls.size());
    walls.insert(walls.end(), lim.walls.begin(), lim.walls.end());
  }
  health_walls_.upload(walls, stream_);
  std::vector<cuda::HealthParams> params(segments);
  for (int k = 0; k < segments; ++k) {
    const HealthLimits& lim = limits[k];
    cuda::HealthParams& p = params[k];
    p.lo = lim.domain_lo, p.hi = lim.domain_hi, p.max_speed = lim.max_speed;
    p.max_overlap_fraction = lim.max_overlap_fraction;
    p.walls = health_walls_.data() + walls_at[k], p.n_walls = static_cast<int>(lim.walls.size());
    p.gravity = lim.gravity;
    p.active = active[k] ? 1 : 0;
  }
  health_params_.upload(params, stream_);
  const std::size_t chunks = static_cast<std::size_t>(std::max(table.chunks, 1));
  partial_.fit(4 * chunks);
  health_keys_.resize(chunks);
  health_scratch_.resize(segments);
  health_result_.resize(segments);
  cuda::launch_health(grains(), list_.view(), table.view(), health_params_.data(), partial_.data(), health_keys_.data(),
                      health_scratch_.data(), health_result_.data(), stream_);
  std::vector<cuda::HealthResult> results(segments);
  SG_CUDA(cudaMemcpyAsync(results.data(), health_result_.data(), segments * sizeof(cuda::HealthResult),
                          cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));

  std::vector<HealthReport> out(segments);
  for (int k = 0; k < segments; ++k) {
    if (!active[k]) continue;
    const cuda::HealthResult& r = results[k];
    HealthReport& rep = out[k];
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
  }
  return out;
}

template <class Real>
HealthReport CudaBackend<Real>::check_health(const HealthLimits& limits) {
  return segment_health(all_chunks_, {limits}, {1})[0];
}

template <class Real>
std::vector<HealthReport> CudaBackend<Real>::check_replica_health(const std::vector<HealthLimits>& limits,
                                                                  const std::vector<char>& active) {
  if (static_cast<int>(limits.size()) != replicas_ || static_cast<int>(active.size()) != replicas_)
    throw std::invalid_argument("check_replica_health: limits and an active flag per replica");
  return segment_health(replica_chunks_, limits, active);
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

#define SG_HEALTH_MEMBERS(R)                                                                                \
  template std::vector<HealthReport> CudaBackend<R>::segment_health(const SegmentTable&,                    \
                                                                    const std::vector<HealthLimits>&,       \
                                                                    const std::vector<char>&);              \
  template HealthReport CudaBackend<R>::check_health(const HealthLimits&);                                  \
  template std::vector<HealthReport> CudaBackend<R>::check_replica_health(const std::vector<HealthLimits>&, \
                                                                          const std::vector<char>&);        \
  template void CudaBackend<R>::keep_checkpoint();                                                          \
  template ParticleView CudaBackend<R>::checkpoint_view();
SG_HEALTH_MEMBERS(float)
SG_HEALTH_MEMBERS(double)
#undef SG_HEALTH_MEMBERS

}  // namespace sg::cuda_detail
