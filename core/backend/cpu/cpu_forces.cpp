// The CPU backend's force loop over its half lists (core/neighbor/half_list.h): first every grain's
// gravity and walls, then each listed pair once, written to both of its grains, slab by slab — the
// slabs of even index, then the odd ones, each slab by one thread in row order. Two slabs done at once
// are two apart and write disjoint grains, and every grain's sum runs in one order that no thread count
// changes: the results are the same bits for any number of threads.
#include <omp.h>

#include <algorithm>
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
  // One per thread, each in cache lines of its own: a batch's counts change at every row, and a line
  // that two cores write moves between them each time.
  struct alignas(64) Batches {
    PairBatch pairs;
    WallBatch walls;
  };
  std::vector<Batches> threads;
  std::vector<GrainArrays<double>> slices;  // each replica's grains
  std::vector<GrainForceModel<double>> models;
};

void CpuBackend::compute_forces(bool store) {
  const GrainArrays<double> all = grains();
  if (blocks_stale_) assign_blocks();
  if (!scratch_) scratch_ = decltype(scratch_)(new ForceScratch, [](ForceScratch* s) { delete s; });
  scratch_->threads.resize(std::max(threads_, 1));
  scratch_->slices.clear(), scratch_->models.clear();
  for (const Replica& rep : replicas_) {
    scratch_->slices.push_back(slice_of(all, rep.first, rep.count));
    scratch_->models.push_back(force_model(rep));
  }
  const std::vector<GrainArrays<double>>& slices = scratch_->slices;
  const std::vector<GrainForceModel<double>>& models = scratch_->models;

  with_force_variant(variant_, [&](auto friction, auto spin, auto planar) {
    constexpr bool kFriction = decltype(friction)::value, kSpin = decltype(spin)::value;
    constexpr bool kPlanar = decltype(planar)::value;
    // One team for the whole evaluation; thread t takes the same run of slabs in every part of it
    // (assign_blocks), and the team waits between the parts.
#pragma omp parallel num_threads(threads_)
    {
      const int me = omp_get_thread_num(), team = omp_get_num_threads();
      WallBatch& walls = scratch_->threads[me].walls;
      PairBatch& batch = scratch_->threads[me].pairs;
      // Gravity and the walls, every grain on its own: its touching walls gathered, then evaluated in
      // lanes and summed after its weight in wall order (cpu_wall_lanes.h); the grain read from its
      // record (grain_rows.h), which the kick and drift (or the rebuild) just wrote.
      for (int b = me; b < threads_; b += team)
        for_grains_of_block(b, [&](int, Replica& rep, int k, int q) {
          const int r = static_cast<int>(&rep - replicas_.data());
          ContactSums& sums = rep.sums[q];
          sums.force = slices[r].mass[k] * models[r].gravity, sums.torque = Vec3d{0, 0, 0}, sums.contacts = 0;
          const std::size_t nw = rep.walls.size();
          if (rep.near_walls[k] == 0 && nw <= 32) return;  // most grains: no wall within reach
          const RowGrain& rec = rep.rows.grain[q];
          const GrainAtContact<double> a = grain_at_contact<double, kSpin, kPlanar>(rec.x, rec.v, rec.w, rec.radius,
                                                                                    rec.mass,
                                                                                    static_cast<int>(rec.material),
                                                                                    models[r]);
          gather_walls<kFriction, kSpin>(a, {rep.wall_spring.data() + static_cast<std::size_t>(k) * nw, 1}, models[r],
                                         rep.near_walls[k], &sums, walls);
          if (walls.n >= kBatchPairs)
            evaluate_and_sum_walls<kFriction, kSpin>(dt_, clamp_normal_, walls), walls.clear();
        });
      evaluate_and_sum_walls<kFriction, kSpin>(dt_, clamp_normal_, walls), walls.clear();
      // The pairs, the slabs of even index of every run, then the odd ones: each row's touching pairs
      // gathered (the others' springs dropped), then evaluated in lanes and summed in the pair-by-pair
      // order (cpu_pair_lanes.h).
      for (int phase = 0; phase < 2; ++phase) {
#pragma omp barrier
        for (int b = me; b < threads_; b += team)
          for (int u = phase_start_[phase][b]; u < phase_start_[phase][b + 1]; ++u) {
            const SlabRef slab = slab_order_[phase_slabs_[phase][u]];
            const int r = slab.r, s = slab.s;
            Replica& rep = replicas_[r];
            auto sum_batch = [&] {
              evaluate_pairs<kFriction, kSpin>(rep.rows, models[r], batch);
              sum_pairs(batch, rep.sums.data());
              batch.clear();
            };
            for (int q = rep.slabs.start[s]; q < rep.slabs.start[s + 1]; ++q) {
              gather_touching<kFriction, kSpin, kPlanar>(rep.rows, rep.list, q, batch);
              if (batch.n >= kBatchPairs) sum_batch();
            }
            sum_batch();
          }
      }
      if (store) {
#pragma omp barrier
      }
      // The sums into the grains' arrays.
      for (int b = me; store && b < threads_; b += team)
        for_grains_of_block(b, [&](int, Replica& rep, int k, int q) {
          const GrainArrays<double>& g = slices[&rep - replicas_.data()];
          const ContactSums& sums = rep.sums[q];
          store_force<double, kSpin, kPlanar>(g, k, sums.force, sums.torque);
          g.contacts[k] = sums.contacts;
        });
    }
  });
}

}  // namespace sg
