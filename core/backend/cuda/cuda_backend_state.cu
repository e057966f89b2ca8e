// CudaBackend<Real>'s checkpoints: everything advance() reads besides the scene, downloaded as it is on
// the device (grains in their cell order, the Verlet list with its capacity and springs, the wall
// springs, the rebuild flags and control words, the field sums not yet taken, the last good state), so
// that the restored backend steps to the same bits. Cell grids and sort scratch are not saved: each
// rebuild makes them anew. A restore reallocates buffers, so the step graph is captured again.
#include <string>

#include "core/backend/cuda/cuda_backend_impl.cuh"
#include "core/io/byte_stream.h"

namespace sg::cuda_detail {

namespace {
constexpr std::uint32_t kCudaStateTag = 0x43554431;  // "CUD1": the layout below

template <class T>
void put_buffer(ByteWriter& out, const DeviceBuffer<T>& b) {
  std::vector<T> host;
  b.download(host);
  out.put(host);
}

// A buffer of exactly `size` elements from the bytes (the layout the state's counts imply).
template <class T>
void get_buffer(ByteReader& in, DeviceBuffer<T>& b, std::uint64_t size, const char* what) {
  std::vector<T> host;
  in.get(host);
  in.expect(host.size(), size, what);
  b.upload(host);
}
}  // namespace

template <class Real>
void CudaBackend<Real>::save_state(ByteWriter& out) {
  SG_CUDA(cudaStreamSynchronize(stream_));
  out.put(kCudaStateTag);
  out.put(name());
  out.put(time_), out.put(counters_), out.put(rebuilds_seen_);
  out.put(std::vector<std::uint64_t>(first_.begin(), first_.end()));
  put_buffer(out, reals_), put_buffer(out, ints_), put_buffer(out, reset_), put_buffer(out, wall_spring_);
  out.put(have_list_), out.put(list_.capacity), out.put(next_list_.capacity);
  put_buffer(out, list_.count), put_buffer(out, list_.partner), put_buffer(out, list_.partner_id);
  put_buffer(out, list_.spring);
  put_buffer(out, rebuild_flags_), put_buffer(out, control_);
  std::vector<char> open;
  for (const Wall<Real>& w : walls_) open.push_back(w.slot_open ? 1 : 0);
  out.put(open);
  put_buffer(out, field_sums_), out.put(field_snapshots_);
  out.put(have_checkpoint_), out.put(checkpoint_n_);
  put_buffer(out, checkpoint_reals_), put_buffer(out, checkpoint_ints_);
}

template <class Real>
void CudaBackend<Real>::restore_state(ByteReader& in, bool grains_only) {
  std::uint32_t tag = 0;
  in.get(tag);
  if (tag != kCudaStateTag) in.fail("not the state of a cuda backend");
  std::string saved_by;
  in.get(saved_by);
  if (saved_by != name())
    in.fail("a state of the " + saved_by + " backend cannot continue on the " + name() + " backend");
  SG_CUDA(cudaStreamSynchronize(stream_));
  in.get(time_), in.get(counters_), in.get(rebuilds_seen_);
  std::vector<std::uint64_t> first;
  in.get(first);
  in.expect(first.size(), static_cast<std::uint64_t>(replicas_) + 1, "replica bounds");
  for (std::size_t r = 0; r + 1 < first.size(); ++r)
    if (first[r + 1] < first[r]) in.fail("a replica's grains do not follow the one before");
  if (first.front() != 0 || first.back() > 0x7fffffffULL) in.fail("the replicas' grains do not start at 0");
  n_ = static_cast<int>(first.back());
  const std::uint64_t n = static_cast<std::uint64_t>(n_), n1 = std::max<std::uint64_t>(n, 1);
  get_buffer(in, reals_, kReals * n, "per-grain reals");
  get_buffer(in, ints_, kInts * n, "per-grain ints");
  get_buffer(in, reset_, n, "reset flags");
  get_buffer(in, wall_spring_, static_cast<std::uint64_t>(n_walls_) * n, "wall springs");
  set_layout(std::vector<std::size_t>(first.begin(), first.end()));

  int capacity = 0, next_capacity = 0;
  in.get(have_list_), in.get(capacity), in.get(next_capacity);
  if (capacity < 0 || next_capacity < 0) in.fail("a neighbour list of negative capacity");
  const std::uint64_t entries = n1 * static_cast<std::uint64_t>(capacity);
  list_.capacity = capacity;
  get_buffer(in, list_.count, n1, "neighbour counts");
  get_buffer(in, list_.partner, entries, "neighbour partners");
  get_buffer(in, list_.partner_id, entries, "neighbour partner ids");
  get_buffer(in, list_.spring, entries, "neighbour springs");
  next_list_.allocate(static_cast<int>(n1), next_capacity);
  get_buffer(in, rebuild_flags_, static_cast<std::uint64_t>(replicas_), "rebuild flags");
  get_buffer(in, control_, 1, "control words");
  std::vector<char> open;
  in.get(open);
  in.expect(open.size(), walls_.size(), "walls");
  if (!grains_only) {
    for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].slot_open = open[w] != 0;
    walls_dev_.upload(walls_);
  }
  // A new run from a saved fill starts its statistics afresh, and keeps its own last good state.
  std::vector<double> sums_host;
  double snapshots = 0;
  in.get(sums_host), in.get(snapshots);
  bool have_checkpoint = false;
  int checkpoint_n = 0;
  in.get(have_checkpoint), in.get(checkpoint_n);
  std::vector<Real> kept_reals;
  std::vector<std::int32_t> kept_ints;
  in.get(kept_reals), in.get(kept_ints);
  if (have_checkpoint && (checkpoint_n < 0 || kept_reals.size() != kReals * static_cast<std::uint64_t>(checkpoint_n) ||
                          kept_ints.size() != kInts * static_cast<std::uint64_t>(checkpoint_n)))
    in.fail("the last good state does not fit its grain count");
  if (!grains_only) {
    field_sums_.upload(sums_host), field_snapshots_ = snapshots;
    checkpoint_reals_.upload(kept_reals), checkpoint_ints_.upload(kept_ints);
    have_checkpoint_ = have_checkpoint, checkpoint_n_ = checkpoint_n;
  } else {
    field_sums_.resize(0), field_snapshots_ = 0;
  }
  SG_CUDA(cudaDeviceSynchronize());
  host_copy_step_ = ~0ULL;
  ++layout_;  // new buffers: the step graph is captured again
}

#define SG_STATE_MEMBERS(R)                              \
  template void CudaBackend<R>::save_state(ByteWriter&); \
  template void CudaBackend<R>::restore_state(ByteReader&, bool);
SG_STATE_MEMBERS(float)
SG_STATE_MEMBERS(double)
#undef SG_STATE_MEMBERS

}  // namespace sg::cuda_detail
