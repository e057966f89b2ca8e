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

namespace sg {

namespace {

// Adds f, t and contacts to a grain's sums.
void add_contact(CpuBackend::ContactSums& sums, const Vec3d& f, const Vec3d& t, int contacts = 1) {
  sums.force += f, sums.torque += t, sums.contacts += contacts;
}

// Touching pairs gathered before they are evaluated together: enough for the lanes to run full, few
// enough for the batch to stay in the L1 cache.
constexpr int kBatchPairs = 64;

}  // namespace

// The evaluated pairs of `batch` into the sums, row by row in the order the scalar loop had them.
void CpuBackend::sum_pairs(Replica& rep, PairBatch& batch) {
  const double *fx = batch.column(PairBatch::kFx), *fy = batch.column(PairBatch::kFy),
               *fz = batch.column(PairBatch::kFz);
  const double *tix = batch.column(PairBatch::kTix), *tiy = batch.column(PairBatch::kTiy);
  const double *tiz = batch.column(PairBatch::kTiz), *tjx = batch.column(PairBatch::kTjx);
  const double *tjy = batch.column(PairBatch::kTjy), *tjz = batch.column(PairBatch::kTjz);
  for (const PairBatch::Row& row : batch.rows) {
    Vec3d force{0, 0, 0}, torque{0, 0, 0};  // the row's own sum, added to its owner at its end
    for (int k = row.begin; k < row.end; ++k) {
      const Vec3d f{fx[k], fy[k], fz[k]};
      force += f, torque += Vec3d{tix[k], tiy[k], tiz[k]};
      add_contact(rep.sums[rep.list.row_of[batch.j[k]]], -f, Vec3d{tjx[k], tjy[k], tjz[k]});
    }
    if (row.end > row.begin) add_contact(rep.sums[row.q], force, torque, row.end - row.begin);
  }
}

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
  batches_.resize(std::max(threads_, 1));
  for (int r = 0; r < replica_count(); ++r)
    for (int s = 0; s < replicas_[r].slabs.count(); ++s) phase[s % 2].push_back({r, s});

  with_force_variant(variant_, [&](auto friction, auto spin, auto planar) {
    constexpr bool kFriction = decltype(friction)::value, kSpin = decltype(spin)::value;
    constexpr bool kPlanar = decltype(planar)::value;
    // Gravity and the walls, every grain on its own.
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < all.n; ++i) {
      const int r = replica_of_[i];
      Replica& rep = replicas_[r];
      const int k = i - rep.first;
      const GrainAtContact<double> a = grain_at_contact<double, kSpin, kPlanar>(slices[r], k, models[r]);
      ContactSums& sums = rep.sums[rep.list.row_of[k]];
      sums.force = a.m * models[r].gravity, sums.torque = Vec3d{0, 0, 0};
      const std::size_t nw = rep.walls.size();
      sums.contacts =
          wall_contacts<double, kFriction, kSpin>(a, {rep.wall_spring.data() + static_cast<std::size_t>(k) * nw, 1},
                                                  models[r], sums.force, sums.torque, rep.near_walls[k]);
    }
    // The pairs, slab by slab: each row's touching pairs gathered (the others' springs dropped), then
    // evaluated in lanes and summed in the pair-by-pair order (cpu_pair_lanes.h).
    for (const std::vector<std::pair<int, int>>& slabs : phase) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
      for (std::size_t t = 0; t < slabs.size(); ++t) {
        const auto [r, s] = slabs[t];
        Replica& rep = replicas_[r];
        PairBatch& batch = batches_[omp_get_thread_num()];
        auto sum_batch = [&] {
          evaluate_pairs<kFriction, kSpin>(slices[r], models[r], batch);
          sum_pairs(rep, batch);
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
