// The CPU backend's force loop over its half lists (core/neighbor/half_list.h): first every grain's
// gravity and walls, then each listed pair once, written to both of its grains, slab by slab — the
// slabs of even index, then the odd ones, each slab by one thread in grain order. Two slabs done at once
// are two apart and write disjoint grains, and every grain's sum runs in one order that no thread count
// changes: the results are the same bits for any number of threads.
#include <omp.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "core/backend/cpu/cpu_backend.h"
#include "core/backend/cpu/cpu_pair_lanes.h"
#include "core/backend/cpu/cpu_wall_lanes.h"

namespace sg {

namespace {

// Touching pairs gathered before they are evaluated together: enough for the lanes to run full, few
// enough for the batch to stay in the L1 cache.
constexpr int kBatchPairs = 64;

}  // namespace

struct CpuBackend::ForceScratch {
  std::vector<PairBatch> pairs;  // one per thread
  std::vector<WallBatch> walls;
};

void CpuBackend::compute_forces() {
  const GrainArrays<double> all = grains();
  std::vector<GrainArrays<double>> slices;
  std::vector<GrainForceModel<double>> models;
  for (const Replica& rep : replicas_) {
    slices.push_back(slice_of(all, rep.first, rep.count));
    models.push_back(force_model(rep));
  }
  // The slabs of each phase, of every replica.
  std::vector<std::pair<int, int>> phase[2];
  if (!scratch_) scratch_ = decltype(scratch_)(new ForceScratch, [](ForceScratch* s) { delete s; });
  scratch_->pairs.resize(std::max(threads_, 1)), scratch_->walls.resize(std::max(threads_, 1));
  for (int r = 0; r < replica_count(); ++r)
    for (int s = 0; s < replicas_[r].slabs.count(); ++s) phase[s % 2].push_back({r, s});

  with_force_variant(variant_, [&](auto friction, auto spin, auto planar) {
    constexpr bool kFriction = decltype(friction)::value, kSpin = decltype(spin)::value;
    constexpr bool kPlanar = decltype(planar)::value;
    // Gravity and the walls, every grain on its own: its touching walls gathered, then evaluated in
    // lanes and summed after its weight in wall order (cpu_wall_lanes.h).
#pragma omp parallel num_threads(threads_)
    {
      WallBatch& walls = scratch_->walls[omp_get_thread_num()];
#pragma omp for schedule(static) nowait
      for (int i = 0; i < all.n; ++i) {
        const int r = replica_of_[i];
        Replica& rep = replicas_[r];
        const int k = i - rep.first;
        ContactSums& sums = rep.sums[rep.list.row_of[k]];
        sums.force = slices[r].mass[k] * models[r].gravity, sums.torque = Vec3d{0, 0, 0}, sums.contacts = 0;
        const std::size_t nw = rep.walls.size();
        if (rep.near_walls[k] == 0 && nw <= 32) continue;  // most grains: no wall within reach
        const GrainAtContact<double> a = grain_at_contact<double, kSpin, kPlanar>(slices[r], k, models[r]);
        gather_walls<kFriction, kSpin>(a, {rep.wall_spring.data() + static_cast<std::size_t>(k) * nw, 1}, models[r],
                                       rep.near_walls[k], &sums, walls);
        if (walls.n >= kBatchPairs) evaluate_and_sum_walls<kFriction, kSpin>(dt_, clamp_normal_, walls), walls.clear();
      }
      evaluate_and_sum_walls<kFriction, kSpin>(dt_, clamp_normal_, walls), walls.clear();
    }
    // The pairs, slab by slab: each row's touching pairs gathered (the others' springs dropped), then
    // evaluated in lanes and summed in the pair-by-pair order (cpu_pair_lanes.h).
    for (const std::vector<std::pair<int, int>>& slabs : phase) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
      for (std::size_t t = 0; t < slabs.size(); ++t) {
        const auto [r, s] = slabs[t];
        Replica& rep = replicas_[r];
        PairBatch& batch = scratch_->pairs[omp_get_thread_num()];
        auto sum_batch = [&] {
          evaluate_pairs<kFriction, kSpin>(slices[r], models[r], batch);
          sum_pairs(batch, rep.sums.data(), rep.list.row_of.data());
          batch.clear();
        };
        for (int q = rep.slabs.start[s]; q < rep.slabs.start[s + 1]; ++q) {
          const int i = rep.slabs.grains[q];
          gather_touching<kFriction, kSpin, kPlanar>(slices[r], i, q, rep.list.row(i), batch);
          if (batch.n >= kBatchPairs) sum_batch();
        }
        sum_batch();
      }
    }
    // The sums into the grains' arrays.
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < all.n; ++i) {
      const int r = replica_of_[i];
      const Replica& rep = replicas_[r];
      const int k = i - rep.first;
      const ContactSums& sums = rep.sums[rep.list.row_of[k]];
      store_force<double, kSpin, kPlanar>(slices[r], k, sums.force, sums.torque);
      slices[r].contacts[k] = sums.contacts;
    }
  });
}

}  // namespace sg
