// CudaBackend<Real>::rebuild: bounding box, cell sort, reorder of every per-grain array, Verlet list
// build with springs carried by partner id, growth of the list on overflow.
#include "core/backend/cuda/cuda_backend_impl.cuh"

namespace sg::cuda_detail {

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


template void CudaBackend<float>::rebuild(const std::vector<std::int32_t>*);
template void CudaBackend<double>::rebuild(const std::vector<std::int32_t>*);

}  // namespace sg::cuda_detail
