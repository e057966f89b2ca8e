// CudaBackend<Real>'s neighbour rebuild: the device-only sequence (bounding box, grid, cell sort, reorder
// of every per-grain array, Verlet list build with springs carried by partner id) that the step graph
// captures, and the host-driven rebuilds around it (removals, growth of the list on overflow).
#include "core/backend/cuda/cuda_backend_impl.cuh"

namespace sg::cuda_detail {

namespace {
// Gather `rows` rows of n into `order` and copy the result back, so that the buffer keeps its address.
template <class T>
void gather_in_place(DeviceBuffer<T>& buf, DeviceBuffer<T>& scratch, int n, int rows, const std::int32_t* order,
                     cudaStream_t s) {
  if (n == 0 || rows == 0) return;
  cuda::launch_gather(buf.data(), n, scratch.data(), n, order, rows, s);
  SG_CUDA(cudaMemcpyAsync(buf.data(), scratch.data(), sizeof(T) * n * rows, cudaMemcpyDeviceToDevice, s));
}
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
void CudaBackend<Real>::size_scratch() {
  const int n1 = std::max(n_, 1);
  const int nw = static_cast<int>(walls_.size());
  scratch_real_.resize(static_cast<std::size_t>(kReals) * n_);
  scratch_int_.resize(static_cast<std::size_t>(kInts) * n_);
  scratch_u8_.resize(n_);
  scratch_wall_.resize(static_cast<std::size_t>(nw) * n_);
  for (auto* b : {&keys_, &keys_sorted_}) b->resize(n1);
  for (auto* b : {&order_, &order_sorted_, &composed_map_}) b->resize(n1);
  max_cells_ = max_grid_cells(n_);
  cell_start_.resize(max_cells_), cell_end_.resize(max_cells_);
  key_bits_ = 1;
  while ((1LL << key_bits_) < max_cells_) ++key_bits_;
  grid_.resize(1);
  bounds_.resize(6);
  // CUB's temporary storage for this n (the sizes depend only on n and the key bits).
  cuda::launch_bounds(grains(), bounds_.data(), nullptr, bounds_temp_bytes_, stream_);
  bounds_temp_.resize(std::max<std::size_t>(bounds_temp_bytes_, 1));
  cuda::sort_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, key_bits_, nullptr,
                     sort_temp_bytes_, stream_);
  sort_temp_.resize(std::max<std::size_t>(sort_temp_bytes_, 1));
  ++layout_;
}

template <class Real>
const std::int32_t* CudaBackend<Real>::rebuild_device(const std::int32_t* pre_map, int old_n, int copy) {
  cudaStream_t s = stream_;
  const cuda::Grains<Real> g = grains();
  // 1. Grid from the bounding box, cell keys, sort by cell.
  std::size_t bytes = bounds_temp_bytes_;
  cuda::launch_bounds(g, bounds_.data(), bounds_temp_.data(), bytes, s);
  cuda::launch_grid_geometry(bounds_.data(), max_radius_, skin_, n_, grid_.data(), s);
  cuda::launch_cell_keys(g, grid_.data(), keys_.data(), order_.data(), s);
  bytes = sort_temp_bytes_;
  cuda::sort_by_cell(keys_.data(), keys_sorted_.data(), order_.data(), order_sorted_.data(), n_, key_bits_,
                     sort_temp_.data(), bytes, s);
  // 2. Every per-grain array into cell order (locality for the force loop).
  const std::int32_t* order = order_sorted_.data();
  gather_in_place(reals_, scratch_real_, n_, kReals, order, s);
  gather_in_place(ints_, scratch_int_, n_, kInts, order, s);
  gather_in_place(reset_, scratch_u8_, n_, 1, order, s);
  gather_in_place(wall_spring_, scratch_wall_, n_, static_cast<int>(walls_.size()), order, s);
  // The row of list_ that each grain had: the sort's order, composed with a removal's if there was one.
  const std::int32_t* map = have_list_ ? order : nullptr;
  if (pre_map) {
    cuda::launch_gather(pre_map, n_, composed_map_.data(), n_, order, 1, s);
    map = composed_map_.data();
  }
  // 3. Cell ranges and the list.
  SG_CUDA(cudaMemsetAsync(cell_start_.data(), 0xff, sizeof(std::int32_t) * max_cells_, s));
  SG_CUDA(cudaMemsetAsync(cell_end_.data(), 0, sizeof(std::int32_t) * max_cells_, s));
  cuda::launch_cell_ranges(keys_sorted_.data(), n_, cell_start_.data(), cell_end_.data(), s);
  SG_CUDA(cudaMemsetAsync(max_count(), 0, sizeof(int), s));
  cuda::launch_build_list(g, grid_.data(), cell_start_.data(), cell_end_.data(), skin_, list_.view(), old_n, map,
                          next_list_.view(), max_count(), s);
  cuda::launch_finish_rebuild(g, next_list_.view(), list_.view(), copy, max_count(), poisoned(), need_rebuild(),
                              rebuild_count(), s);
  return map;
}

template <class Real>
void CudaBackend<Real>::rebuild(const std::vector<std::int32_t>* keep_order) {
  const int old_n = n_;
  const std::int32_t* pre_map = nullptr;
  if (keep_order) {  // a removal: keep these grains, in this order, then sort as usual
    removal_map_.upload(*keep_order);
    n_ = static_cast<int>(keep_order->size());
    const std::int32_t* order = removal_map_.data();
    gather_resize(reals_, scratch_real_, old_n, n_, kReals, order, stream_);
    gather_resize(ints_, scratch_int_, old_n, n_, kInts, order, stream_);
    gather_resize(reset_, scratch_u8_, old_n, n_, 1, order, stream_);
    gather_resize(wall_spring_, scratch_wall_, old_n, n_, static_cast<int>(walls_.size()), order, stream_);
    size_scratch();
    pre_map = order;
  }
  // The list is built into next_list_; it is copied into list_ when both have the same shape, else
  // the two are swapped (first build, removal).
  const int n1 = std::max(n_, 1), capacity = std::max(list_.capacity, tight_list_ ? 1 : kInitialListCapacity);
  if (next_list_.capacity != capacity || next_list_.count.size() != static_cast<std::size_t>(n1)) {
    next_list_.allocate(n1, capacity);
    ++layout_;
  }
  const bool same_shape = have_list_ && !keep_order && list_.capacity == capacity;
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
  force_rebuild_ = false;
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
    cuda::launch_build_list(grains(), grid_.data(), cell_start_.data(), cell_end_.data(), skin_, list_.view(), old_n,
                            map, next_list_.view(), max_count(), stream_);
    cuda::launch_finish_rebuild(grains(), next_list_.view(), list_.view(), cuda::kNoCopy, max_count(), poisoned(),
                                need_rebuild(), rebuild_count(), stream_);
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
  template void CudaBackend<R>::size_scratch();                                               \
  template const std::int32_t* CudaBackend<R>::rebuild_device(const std::int32_t*, int, int); \
  template void CudaBackend<R>::rebuild(const std::vector<std::int32_t>*);                    \
  template void CudaBackend<R>::finish_overflowed_rebuild(const std::int32_t*, int);          \
  template void CudaBackend<R>::read_flags();
SG_REBUILD_MEMBERS(float)
SG_REBUILD_MEMBERS(double)
#undef SG_REBUILD_MEMBERS

}  // namespace sg::cuda_detail
