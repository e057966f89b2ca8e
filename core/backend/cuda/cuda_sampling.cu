// CudaBackend<Real>'s sampling: grains below the removal plane, the top layer for recycling, the
// time-series totals, the field sums and the render records, each computed on the device; only the
// selected grains or a few numbers cross to the host.
#include "core/backend/cuda/cuda_backend_impl.cuh"

#include <cstring>
#include <stdexcept>
#include <string>

namespace sg::cuda_detail {

template <class Real>
template <class Flag>
void CudaBackend<Real>::select_grains(Flag&& flag, const std::vector<std::pair<int, int>>& row_ranges,
                                      std::vector<std::int32_t>& index, std::vector<Real>& values) {
  const std::size_t n1 = std::max(n_, 1);
  select_flags_.fit(n1), select_iota_.fit(n1), select_index_.fit(n1), select_count_.fit(1);
  flag(select_flags_.data(), select_iota_.data());
  std::size_t bytes = 0;
  cuda::select_flagged(select_iota_.data(), select_flags_.data(), select_index_.data(), select_count_.data(), n_,
                       nullptr, bytes, stream_);
  select_temp_.fit(std::max<std::size_t>(bytes, 1));
  cuda::select_flagged(select_iota_.data(), select_flags_.data(), select_index_.data(), select_count_.data(), n_,
                       select_temp_.data(), bytes, stream_);
  const int k = read_flag(select_count_.data());
  int rows = 0;
  for (const auto& range : row_ranges) rows += range.second;
  index.assign(k, 0);
  values.assign(static_cast<std::size_t>(k) * rows, Real(0));
  if (k == 0) return;
  select_values_.fit(static_cast<std::size_t>(k) * rows);
  int at = 0;
  for (const auto& [first, count] : row_ranges) {
    cuda::launch_gather(real(first), n_, select_values_.data() + static_cast<std::size_t>(at) * k, k,
                        select_index_.data(), count, stream_);
    at += count;
  }
  SG_CUDA(cudaMemcpyAsync(index.data(), select_index_.data(), k * sizeof(std::int32_t), cudaMemcpyDeviceToHost,
                          stream_));
  SG_CUDA(cudaMemcpyAsync(values.data(), select_values_.data(), values.size() * sizeof(Real), cudaMemcpyDeviceToHost,
                          stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
}

template <class Real>
GrainSelection CudaBackend<Real>::grains_below(double z) {
  std::vector<std::int32_t> idx;
  std::vector<Real> rows;  // the state rows 0..16: x y z, v, ω, F, T, radius, mass
  select_grains([&](std::uint8_t* flags,
                    std::int32_t* iota) { cuda::launch_flag_below(grains(), Real(z), flags, iota, stream_); },
                {{0, kStateReals}}, idx, rows);
  const std::size_t k = idx.size();
  auto at = [&](int row, std::size_t j) { return double(rows[row * k + j]); };
  GrainSelection s;
  for (std::size_t j = 0; j < k; ++j) {
    s.index.push_back(static_cast<std::size_t>(idx[j]));
    s.centre.push_back({at(0, j), at(1, j), at(2, j)});
    s.velocity.push_back({at(3, j), at(4, j), at(5, j)});
    s.spin.push_back({at(6, j), at(7, j), at(8, j)});
    s.radius.push_back(at(15, j));
    s.mass.push_back(at(16, j));
  }
  return s;
}

template <class Real>
TopLayer CudaBackend<Real>::top_layer(double level) {
  TopLayer t;
  if (n_ == 0) return t;
  std::vector<std::int32_t> idx;
  std::vector<Real> rows;  // x y z and the radius (state rows 0..2 and 15) of the top layer alone
  select_grains([&](std::uint8_t* flags,
                    std::int32_t* iota) { cuda::launch_flag_top(grains(), level, flags, iota, stream_); },
                {{0, 3}, {15, 1}}, idx, rows);
  const std::size_t k = idx.size();
  t.index.resize(k), t.centre.resize(k), t.radius.resize(k);
  for (std::size_t j = 0; j < k; ++j) {
    t.index[j] = static_cast<std::size_t>(idx[j]);
    t.centre[j] = {double(rows[j]), double(rows[k + j]), double(rows[2 * k + j])};
    t.radius[j] = double(rows[3 * k + j]);
  }
  return t;
}

template <class Real>
std::vector<StateTotals> CudaBackend<Real>::segment_totals(const SegmentTable& table,
                                                           const std::vector<double>& z_level) {
  const int segments = table.segments;
  levels_.upload(z_level, stream_);
  partial_.fit(4 * static_cast<std::size_t>(std::max(table.chunks, 1)));
  totals_out_.resize(4 * static_cast<std::size_t>(segments));
  cuda::launch_totals(grains(), table.view(), levels_.data(), partial_.data(), totals_out_.data(), stream_);
  std::vector<double> h(4 * static_cast<std::size_t>(segments));
  SG_CUDA(cudaMemcpyAsync(h.data(), totals_out_.data(), h.size() * sizeof(double), cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
  std::vector<StateTotals> out(segments);
  for (int k = 0; k < segments; ++k) {
    StateTotals& t = out[k];
    t.kinetic_translational = h[4 * k], t.kinetic_rotational = h[4 * k + 1], t.contacts = h[4 * k + 2];
    t.above = static_cast<std::int64_t>(h[4 * k + 3]);
  }
  return out;
}

template <class Real>
StateTotals CudaBackend<Real>::totals(double z_level) {
  return segment_totals(all_chunks_, {z_level})[0];
}

template <class Real>
std::vector<StateTotals> CudaBackend<Real>::replica_totals(const std::vector<double>& z_level) {
  if (static_cast<int>(z_level.size()) != replicas_)
    throw std::invalid_argument("replica_totals: one level per replica");
  return segment_totals(replica_chunks_, z_level);
}

template <class Real>
bool CudaBackend<Real>::sample_fields(const std::vector<FieldGridParams>& grids, Vec3d gravity,
                                      const std::vector<double>& eps) {
  if (static_cast<int>(grids.size()) != replicas_)
    throw std::invalid_argument("sample_fields: " + std::to_string(grids.size()) + " grids for " +
                                std::to_string(replicas_) + " replicas; one per replica");
  std::vector<std::uint32_t> first(grids.size());
  std::size_t cells = 0;
  for (std::size_t r = 0; r < grids.size(); ++r) {
    first[r] = static_cast<std::uint32_t>(cells);
    cells += static_cast<std::size_t>(grids[r].nu) * grids[r].nz;
  }
  if (cells >= 0xffffffffULL) throw std::length_error("sample_fields: more field cells than 32-bit keys number");
  const std::size_t size = cells * (kFieldSumsFixed + eps.size());
  if (field_sums_.size() != size) {  // first sample (or new grids): start from zero
    field_sums_.resize(size);
    field_sums_.zero(stream_);
    field_snapshots_ = 0;
  }
  if (field_eps_host_ != eps) field_eps_.upload(eps, stream_), field_eps_host_ = eps;
  if (field_first_host_ != first) field_first_.upload(first, stream_), field_first_host_ = first;
  if (field_grids_.size() != grids.size() ||
      std::memcmp(field_grids_host_.data(), grids.data(), grids.size() * sizeof(FieldGridParams)) != 0) {
    field_grids_host_ = grids;
    field_grids_.upload(field_grids_host_, stream_);
  }
  const std::size_t n = static_cast<std::size_t>(std::max(n_, 1));
  if (field_keys_.size() < n) {
    field_keys_.resize(n), field_keys_sorted_.resize(n), field_order_.resize(n), field_order_sorted_.resize(n);
    field_sort_temp_.resize(std::max<std::size_t>(cuda::field_sort_temp_bytes(static_cast<int>(n)), 1));
  }
  const cuda::FieldSortBuffers sort{field_keys_.data(),         field_keys_sorted_.data(), field_order_.data(),
                                    field_order_sorted_.data(), field_sort_temp_.data(),   field_sort_temp_.size()};
  const cuda::FieldGrids on_device{replicas_, field_grids_.data(), field_first_.data(), replicas().of};
  cuda::launch_sample_fields(grains(), on_device, static_cast<int>(cells), gravity, field_eps_.data(),
                             static_cast<int>(eps.size()), field_sums_.data(), sort, stream_);
  field_snapshots_ += 1;
  return true;
}

template <class Real>
bool CudaBackend<Real>::take_field_sums(std::vector<double>& sums, double& snapshots) {
  if (field_sums_.size() == 0 || field_snapshots_ == 0) return false;
  SG_CUDA(cudaStreamSynchronize(stream_));
  field_sums_.download(sums);
  snapshots = field_snapshots_;
  field_sums_.zero(stream_);
  field_snapshots_ = 0;
  return true;
}

template <class Real>
void CudaBackend<Real>::pack_instances(GrainInstance* dst, MemorySpace space, Vec3d gravity) {
  if (space == MemorySpace::Device) {
    cuda::launch_pack_instances(grains(), dst, gravity, stream_);
    SG_CUDA(cudaStreamSynchronize(stream_));  // the caller (OpenGL) reads dst next
    return;
  }
  instances_.resize(std::max(n_, 1));
  cuda::launch_pack_instances(grains(), instances_.data(), gravity, stream_);
  SG_CUDA(cudaMemcpyAsync(dst, instances_.data(), n_ * sizeof(GrainInstance), cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
}

#define SG_SAMPLING_MEMBERS(R)                                                                                         \
  template GrainSelection CudaBackend<R>::grains_below(double);                                                        \
  template TopLayer CudaBackend<R>::top_layer(double);                                                                 \
  template std::vector<StateTotals> CudaBackend<R>::segment_totals(const SegmentTable&, const std::vector<double>&);   \
  template StateTotals CudaBackend<R>::totals(double);                                                                 \
  template std::vector<StateTotals> CudaBackend<R>::replica_totals(const std::vector<double>&);                        \
  template bool CudaBackend<R>::sample_fields(const std::vector<FieldGridParams>&, Vec3d, const std::vector<double>&); \
  template bool CudaBackend<R>::take_field_sums(std::vector<double>&, double&);                                        \
  template void CudaBackend<R>::pack_instances(GrainInstance*, MemorySpace, Vec3d);
SG_SAMPLING_MEMBERS(float)
SG_SAMPLING_MEMBERS(double)
#undef SG_SAMPLING_MEMBERS

}  // namespace sg::cuda_detail
