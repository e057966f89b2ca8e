// CudaBackend<Real>'s neighbour rebuild: the device-only sequence (bounding boxes, grids, cell sort,
// reorder of every per-grain array, Verlet list build with springs carried by partner id) that the step
// graph captures, and the host-driven rebuilds around it (removals, growth of the list on overflow).
// Every step of it covers all replicas in one launch and rebuilds only the flagged ones (a grain of
// theirs passed its trigger, or a command asked): the others keep their grain order, rows and
// reference positions untouched, as they would alone.
#include "core/backend/cuda/cuda_backend_impl.cuh"

namespace sg::cuda_detail {

namespace {
// Gather `rows` rows of old_n into new rows of n (a removal): the buffer is reallocated.
template <class T>
void gather_resize(DeviceBuffer<T>& buf, DeviceBuffer<T>& scratch, int old_n, int n, int rows,
                   const std::int32_t* order, cudaStream_t s) {
  scratch.resize(static_cast<std::size_t>(n) * rows);
  cuda::launch_gather(buf.data(), old_n, scratch.data(), n, order, rows, s);
  buf.swap(scratch);
}
}  // namespace

template <class Real>
void CudaBackend<Real>::set_layout(const std::vector<std::size_t>& first) {
  first_ = first;
  first_dev_.upload(std::vector<std::int32_t>(first.begin(), first.end()), stream_);
  replica_chunks_.upload(reduction_chunks(first_, cuda::kReductionChunk), stream_);
  all_chunks_.upload(reduction_chunks({0, first_.back()}, cuda::kReductionChunk), stream_);
  size_scratch();
}

template <class Real>
void CudaBackend<Real>::size_scratch() {
  const int n1 = std::max(n_, 1);
  scratch_real_.resize(static_cast<std::size_t>(kReals) * n_);
  scratch_int_.resize(static_cast<std::size_t>(kInts) * n_);
  scratch_u8_.resize(n_);
  scratch_wall_.resize(static_cast<std::size_t>(n_walls_) * n_);
  for (auto* b : {&keys_, &keys_sorted_}) b->resize(n1);
  for (auto* b : {&order_, &order_sorted_, &composed_map_}) b->resize(n1);
  // One grid per replica, numbered one after another: at most Σ (2 n_r + 8) cells (2n + 8 for one).
  max_cells_ = replica_cell_cap(first_);
  cell_start_.resize(max_cells_), cell_end_.resize(max_cells_);
  key_bits_ = 1;
  while ((1LL << key_bits_) < max_cells_) ++key_bits_;
  grid_.resize(replicas_);
  bounds_.resize(6 * static_cast<std::size_t>(replicas_));
  // The local keys of a replica's grid: at most max_grid_cells of its grains.
  local_key_bits_ = 1;
  for (int r = 0; r < replicas_; ++r)
    while ((1LL << local_key_bits_) < max_grid_cells(static_cast<int>(first_[r + 1] - first_[r]))) ++local_key_bits_;
  segment_begin_.resize(std::max(replicas_, 1)), segment_end_.resize(std::max(replicas_, 1));
  // CUB's temporary storage for this n (the size depends only on n, the segments and the key bits).
  if (segmented_sort_)
    cuda::sort_flagged_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, replicas_,
                               segment_begin_.data(), segment_end_.data(), local_key_bits_, nullptr, sort_temp_bytes_,
                               stream_);
  else
    cuda::sort_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, key_bits_, nullptr,
                       sort_temp_bytes_, stream_);
  sort_temp_.resize(std::max<std::size_t>(sort_temp_bytes_, 1));
  ++layout_;
}

template <class Real>
const std::int32_t* CudaBackend<Real>::rebuild_device(const std::int32_t* pre_map, int old_n, int copy) {
  cudaStream_t s = stream_;
  const cuda::Grains<Real> g = grains();
  const cuda::Replicas<Real> rep = replicas();
  if (rebuild_all_) cuda::launch_flag_all(rep.rebuild, replicas_, s);
  // 1. Each flagged replica's grid from its bounding box, cell keys, sort by cell: each flagged
  // replica's segment on its own (SANDGLASS_CUDA_SORT=global: all grains at once, the replicas' cells
  // numbered one after another, so each replica's grains stay in its slice).
  cuda::launch_bounds(g, replica_chunks_.view(), rep, bounds_.data(), s);
  cuda::launch_grid_geometry(bounds_.data(), rep, grid_.data(), s);
  std::size_t bytes = sort_temp_bytes_;
  if (segmented_sort_) {
    cuda::launch_local_cell_keys(g, grid_.data(), rep, keys_.data(), order_.data(), keys_sorted_.data(),
                                 order_sorted_.data(), segment_begin_.data(), segment_end_.data(), s);
    cuda::sort_flagged_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, replicas_,
                               segment_begin_.data(), segment_end_.data(), local_key_bits_, sort_temp_.data(), bytes,
                               s);
  } else {
    cuda::launch_cell_keys(g, grid_.data(), rep, keys_.data(), order_.data(), s);
    cuda::sort_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, key_bits_,
                       sort_temp_.data(), bytes, s);
  }
  // 2. The flagged replicas' per-grain arrays into cell order (locality for the force loop).
  const std::int32_t* order = order_sorted_.data();
  const cuda::ReorderBuffers<Real> buffers{{reals_.data(), scratch_real_.data(), kReals},
                                           {ints_.data(), scratch_int_.data(), kInts},
                                           {reset_.data(), scratch_u8_.data(), 1},
                                           {wall_spring_.data(), scratch_wall_.data(), n_walls_}};
  cuda::launch_reorder_flagged(buffers, n_, order, rep, s);
  // The row of list_ that each grain had: the sort's order, composed with a removal's if there was one.
  const std::int32_t* map = have_list_ ? order : nullptr;
  if (pre_map) {
    cuda::launch_gather(pre_map, n_, composed_map_.data(), n_, order, 1, s);
    map = composed_map_.data();
  }
  // 3. Cell ranges and the list.
  SG_CUDA(cudaMemsetAsync(cell_start_.data(), 0xff, sizeof(std::int32_t) * max_cells_, s));
  SG_CUDA(cudaMemsetAsync(cell_end_.data(), 0, sizeof(std::int32_t) * max_cells_, s));
  cuda::launch_cell_ranges(keys_sorted_.data(), n_, cell_start_.data(), cell_end_.data(),
                           segmented_sort_ ? grid_.data() : nullptr, segmented_sort_ ? rep.of : nullptr, s);
  SG_CUDA(cudaMemsetAsync(max_count(), 0, sizeof(int), s));
  cuda::launch_build_list(g, grid_.data(), cell_start_.data(), cell_end_.data(), rep, list_.view(), old_n, map,
                          copy == cuda::kNoCopy, next_list_.view(), max_count(), s);
  cuda::launch_finish_rebuild(g, next_list_.view(), list_.view(), copy, rep, max_count(), poisoned(), need_rebuild(),
                              rebuild_count(), s);
  return map;
}

template <class Real>
void CudaBackend<Real>::rebuild(const ReplicaRemoval* removal) {
  const int old_n = n_;
  const std::int32_t* pre_map = nullptr;
  if (removal) {  // keep these grains, in this order (replicas stay contiguous), then sort as usual
    removal_map_.upload(removal->kept, stream_);
    n_ = static_cast<int>(removal->kept.size());
    const std::int32_t* order = removal_map_.data();
    gather_resize(reals_, scratch_real_, old_n, n_, kReals, order, stream_);
    gather_resize(ints_, scratch_int_, old_n, n_, kInts, order, stream_);
    gather_resize(reset_, scratch_u8_, old_n, n_, 1, order, stream_);
    gather_resize(wall_spring_, scratch_wall_, old_n, n_, n_walls_, order, stream_);
    set_layout(removal->first);
    pre_map = order;
  }
  // The list is built into next_list_; it is copied into list_ when both have the same shape, else
  // the two are swapped (first build, removal).
  const int n1 = std::max(n_, 1), capacity = std::max(list_.capacity, tight_list_ ? 1 : kInitialListCapacity);
  if (next_list_.capacity != capacity || next_list_.count.size() != static_cast<std::size_t>(n1)) {
    next_list_.allocate(n1, capacity);
    ++layout_;
  }
  const bool same_shape = have_list_ && !removal && list_.capacity == capacity;
  const std::int32_t* map = rebuild_device(pre_map, old_n, same_shape ? cuda::kCopyList : cuda::kNoCopy);
  read_flags();
  if (host_control_->poisoned) {
    finish_overflowed_rebuild(map, old_n);
  } else if (!same_shape) {
    std::swap(list_, next_list_);
    next_list_.allocate(n1, list_.capacity);
    ++layout_;
  }
  have_list_ = true;
}

template <class Real>
void CudaBackend<Real>::finish_overflowed_rebuild(const std::int32_t* map, int old_n) {
  const int n1 = std::max(n_, 1);
  for (;;) {
    const int need = host_control_->max_count;
    next_list_.allocate(n1, list_capacity_for(need, tight_list_));
    ++counters_.list_growths;
    SG_CUDA(cudaMemsetAsync(max_count(), 0, sizeof(int), stream_));
    SG_CUDA(cudaMemsetAsync(poisoned(), 0, sizeof(int), stream_));
    cuda::launch_build_list(grains(), grid_.data(), cell_start_.data(), cell_end_.data(), replicas(), list_.view(),
                            old_n, map, /*keep_rows=*/true, next_list_.view(), max_count(), stream_);
    cuda::launch_finish_rebuild(grains(), next_list_.view(), list_.view(), cuda::kNoCopy, replicas(), max_count(),
                                poisoned(), need_rebuild(), rebuild_count(), stream_);
    read_flags();
    if (!host_control_->poisoned) break;
  }
  std::swap(list_, next_list_);
  next_list_.allocate(n1, list_.capacity);
  ++layout_;
}

template <class Real>
void CudaBackend<Real>::read_flags() {
  SG_CUDA(cudaMemcpyAsync(host_control_, control_.data(), sizeof(ControlWords), cudaMemcpyDeviceToHost, stream_));
  SG_CUDA(cudaStreamSynchronize(stream_));
  const unsigned done = host_control_->rebuilds;
  counters_.neighbor_rebuilds += done - rebuilds_seen_;
  rebuilds_seen_ = done;
}

#define SG_REBUILD_MEMBERS(R)                                                                 \
  template void CudaBackend<R>::set_layout(const std::vector<std::size_t>&);                  \
  template void CudaBackend<R>::size_scratch();                                               \
  template const std::int32_t* CudaBackend<R>::rebuild_device(const std::int32_t*, int, int); \
  template void CudaBackend<R>::rebuild(const ReplicaRemoval*);                               \
  template void CudaBackend<R>::finish_overflowed_rebuild(const std::int32_t*, int);          \
  template void CudaBackend<R>::read_flags();
SG_REBUILD_MEMBERS(float)
SG_REBUILD_MEMBERS(double)
#undef SG_REBUILD_MEMBERS

}  // namespace sg::cuda_detail
