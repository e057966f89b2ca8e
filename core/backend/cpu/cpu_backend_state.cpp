// CpuBackend's checkpoints: everything advance() reads besides the scene, as it is in memory. The
// cell grids are not saved: each rebuild makes its grid anew from the positions.
#include <algorithm>
#include <string>

#include "core/backend/cpu/cpu_backend.h"
#include "core/io/byte_stream.h"

namespace sg {

namespace {
constexpr std::uint32_t kCpuStateTag = 0x43505532;  // "CPU2": the layout below (half lists with their slabs)
}

void CpuBackend::save_state(ByteWriter& out) {
  out.put(kCpuStateTag);
  out.put(time_), out.put(counters_);
  put_state(out, state_);
  out.put(replica_of_), out.put(x_ref_), out.put(y_ref_), out.put(z_ref_), out.put(reset_);
  out.put<std::uint64_t>(replicas_.size());
  for (const Replica& rep : replicas_) {
    out.put(rep.first), out.put(rep.count), out.put(rep.force_rebuild);
    out.put<std::uint64_t>(rep.walls.size());
    for (const Wall<double>& w : rep.walls) out.put(w.slot_open);
    out.put(rep.wall_spring);
    out.put(rep.list.offset), out.put(rep.list.partner), out.put(rep.list.partner_id), out.put(rep.list.spring);
    out.put(rep.slabs.start), out.put(rep.slabs.grains), out.put(rep.list.row_of);
  }
  put_state(out, checkpoint_);
}

void CpuBackend::restore_state(ByteReader& in, bool grains_only) {
  std::uint32_t tag = 0;
  in.get(tag);
  if (tag != kCpuStateTag) in.fail("not the state of a cpu backend");
  in.get(time_), in.get(counters_);
  get_state(in, state_);
  const std::size_t n = state_.size();
  for (const std::int32_t m : state_.material)
    if (m < 0 || m >= n_materials_) in.fail("a grain's material is not one of the scene's");
  in.get(replica_of_), in.get(x_ref_), in.get(y_ref_), in.get(z_ref_), in.get(reset_);
  for (std::size_t size : {replica_of_.size(), x_ref_.size(), y_ref_.size(), z_ref_.size(), reset_.size()})
    in.expect(size, n, "per-grain values");
  std::uint64_t replicas = 0;
  in.get(replicas);
  in.expect(replicas, replicas_.size(), "replicas");
  std::size_t next_first = 0;
  for (Replica& rep : replicas_) {
    in.get(rep.first), in.get(rep.count), in.get(rep.force_rebuild);
    if (rep.first < 0 || rep.count < 0 || static_cast<std::size_t>(rep.first) != next_first ||
        static_cast<std::size_t>(rep.first + rep.count) > n)
      in.fail("a replica's grains do not follow the one before");
    next_first += static_cast<std::size_t>(rep.count);
    std::uint64_t walls = 0;
    in.get(walls);
    in.expect(walls, rep.walls.size(), "walls");
    for (Wall<double>& w : rep.walls) {
      bool open = false;
      in.get(open);
      if (!grains_only) w.slot_open = open;
    }
    in.get(rep.wall_spring);
    in.expect(rep.wall_spring.size(), static_cast<std::uint64_t>(rep.count) * walls, "wall springs");
    in.get(rep.list.offset), in.get(rep.list.partner), in.get(rep.list.partner_id), in.get(rep.list.spring);
    const std::size_t entries = rep.list.partner.size();
    in.expect(rep.list.offset.size(), static_cast<std::uint64_t>(rep.count) + 1, "neighbour-list rows");
    in.expect(rep.list.partner_id.size(), entries, "neighbour partners");
    in.expect(rep.list.spring.size(), entries, "neighbour springs");
    if (rep.list.offset.front() != 0 || static_cast<std::size_t>(rep.list.offset.back()) != entries ||
        !std::is_sorted(rep.list.offset.begin(), rep.list.offset.end()))
      in.fail("a neighbour list's rows do not cover its entries");
    for (std::int32_t p : rep.list.partner)
      if (p < 0 || p >= rep.count) in.fail("a neighbour list names a grain outside its replica");
    in.get(rep.slabs.start), in.get(rep.slabs.grains), in.get(rep.list.row_of);
    in.expect(rep.slabs.grains.size(), static_cast<std::uint64_t>(rep.count), "grains in the slabs");
    in.expect(rep.list.row_of.size(), static_cast<std::uint64_t>(rep.count), "rows of the slabs' grains");
    rep.sums.resize(static_cast<std::size_t>(rep.count));
    if (rep.slabs.start.empty() || rep.slabs.start.front() != 0 ||
        static_cast<std::size_t>(rep.slabs.start.back()) != rep.slabs.grains.size() ||
        !std::is_sorted(rep.slabs.start.begin(), rep.slabs.start.end()))
      in.fail("a neighbour list's slabs do not cover its grains");
    for (int q = 0; q < rep.count; ++q) {
      const std::int32_t i = rep.slabs.grains[q];
      if (i < 0 || i >= rep.count || rep.list.row_of[i] != q) in.fail("a slab names a grain outside its replica");
    }
  }
  in.expect(next_first, n, "grains in the replicas");
  for (int r = 0; r < replica_count(); ++r) find_near_walls(r);
  for (std::size_t i = 0; i < n; ++i)
    if (replica_of_[i] < 0 || replica_of_[i] >= static_cast<std::int32_t>(replicas_.size()) ||
        static_cast<int>(i) < replicas_[replica_of_[i]].first ||
        static_cast<int>(i) >= replicas_[replica_of_[i]].first + replicas_[replica_of_[i]].count)
      in.fail("a grain's replica does not hold it");
  for (int r = 0; r < replica_count(); ++r) put_records(r);
  ParticleState kept;
  get_state(in, kept);
  if (!grains_only) checkpoint_ = std::move(kept);
}

}  // namespace sg
