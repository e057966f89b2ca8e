// The CPU force loop's grain–wall contacts in lanes, as its pairs are (cpu_pair_lanes.h): each grain's
// touching walls are found one by one (touches_wall, a few dot products), their contact points
// gathered into columns, the shared wall physics (touching_wall, grain_forces.h) evaluates kPairLanes of
// them side by side, and their forces are summed into each grain in wall order, after its weight: the
// order of wall_contacts(), so the same bits. In a quasi-2D hopper most grains touch a front or back
// plate, so the walls' square roots and divisions are a good part of a step.
#pragma once

#include <cstdint>
#include <vector>

#include "core/backend/cpu/cpu_pair_lanes.h"

namespace sg {

// The wall law's inputs (unit normal, m, m/s, kg) and outputs (N, N m), one column each.
struct WallColumns {
  // clang-format off
  enum Column {
    kNx, kNy, kNz, kOverlap, kVx, kVy, kVz, kR, kM, kSx, kSy, kSz,
    kFx, kFy, kFz, kTx, kTy, kTz, kColumns
  };
  // clang-format on
};

// One thread's touching grain–wall contacts gathered but not yet summed, in columns.
struct WallBatch : WallColumns, LaneColumns<WallColumns::kColumns> {
  std::vector<ContactSums*> sums;               // each contact's grain
  std::vector<const PairMaterial<double>*> pm;  // its grain and wall's pair
  std::vector<Vec3<double>*> spring;            // its tangential spring

  void reserve(int more) {
    if (grow(more)) sums.resize(capacity), pm.resize(capacity), spring.resize(capacity);
  }
  void clear() { n = 0; }
};

// The touching walls of grain a (of `near`, as wall_contacts() looks at them) into the batch, for its
// sums `sums`; the others' springs are dropped (the contact opened).
template <bool kFriction, bool kSpin>
inline void gather_walls(const GrainAtContact<double>& a, WallSprings<double> springs, const GrainForceModel<double>& p,
                         std::uint32_t near, ContactSums* sums, WallBatch& b) {
  using pair_lanes_detail::put3;
  b.reserve(p.n_walls);
  auto look_at = [&](int w) {
    ContactPoint<double> c;
    Vec3<double>& spring = springs.spring[w * springs.stride];
    if (!touches_wall<double, kSpin>(a, p, w, c)) {
      // The contact opened (or never was): its spring dropped, written only where it is not zero yet.
      if constexpr (kFriction) {
        std::uint64_t sx, sy, sz;
        __builtin_memcpy(&sx, &spring.x, 8), __builtin_memcpy(&sy, &spring.y, 8), __builtin_memcpy(&sz, &spring.z, 8);
        if ((sx | sy | sz) != 0) spring = Vec3<double>{0, 0, 0};
      }
      return;
    }
    const int k = b.n++;
    double* q = b.at(k);
    put3(q, WallBatch::kNx, c.normal), q[WallBatch::kOverlap * kPairLanes] = c.overlap;
    put3(q, WallBatch::kVx, c.relative_velocity);
    q[WallBatch::kR * kPairLanes] = c.effective_radius, q[WallBatch::kM * kPairLanes] = c.effective_mass;
    put3(q, WallBatch::kSx, kFriction ? spring : Vec3<double>{0, 0, 0});
    b.sums[k] = sums, b.pm[k] = &p.wall_pairs[a.material * p.n_walls + w], b.spring[k] = &spring;
  };
  // The near walls in ascending order, set bit by set bit (a test of every bit would mispredict, the
  // walls near a grain varying from grain to grain), then those from the 33rd on.
  for (std::uint32_t bits = near & (p.n_walls >= 32 ? ~0u : (1u << p.n_walls) - 1); bits != 0; bits &= bits - 1)
    look_at(__builtin_ctz(bits));
  for (int w = 32; w < p.n_walls; ++w) look_at(w);
}

// Evaluates contacts [0, n) of `b`, kPairLanes at a time, writes their springs back and adds their
// forces and torques to their grains' sums in batch order (each grain's in wall order).
template <bool kFriction, bool kSpin>
void evaluate_and_sum_walls(double dt, bool clamp_normal, WallBatch& b) {
  using L = PairLanes;
  using pair_lanes_detail::get3;
  using pair_lanes_detail::lanes3_of;
  using pair_lanes_detail::lanes_of;
  using pair_lanes_detail::store3;
  if (!pair_lanes_detail::ready_for_lanes(b)) return;
  const int n = b.n;
  PairMaterial<L> pm;
  const PairMaterial<double>* lane_pm[kPairLanes] = {};
  for (int k = 0; k < n; k += kPairLanes) {
    for (int l = 0; l < kPairLanes; ++l) {  // each lane's pair, set only where it changed
      const PairMaterial<double>* p = b.pm[k + l < n ? k + l : 0];
      if (p != lane_pm[l]) pair_lanes_detail::set_lane(pm, l, *p), lane_pm[l] = p;
    }
    ContactPoint<L> c;
    c.normal = lanes3_of(b, WallBatch::kNx, k), c.overlap = lanes_of(b, WallBatch::kOverlap, k);
    c.relative_velocity = lanes3_of(b, WallBatch::kVx, k);
    c.effective_radius = lanes_of(b, WallBatch::kR, k), c.effective_mass = lanes_of(b, WallBatch::kM, k);
    c.lever_arm = c.effective_radius;  // a wall's contact: R* = the lever arm = the radius (wall.h)
    Vec3<L> spring = lanes3_of(b, WallBatch::kSx, k), force, torque{0, 0, 0};
    touching_wall<L, kFriction, kSpin>(c, pm, L(dt), clamp_normal, spring, force, torque);
    store3(b, WallBatch::kFx, k, force), store3(b, WallBatch::kTx, k, torque);
    if constexpr (kFriction)
      for (int l = 0; l < kPairLanes && k + l < n; ++l)
        *b.spring[k + l] = Vec3<double>{spring.x[l], spring.y[l], spring.z[l]};
  }
  for (int k = 0; k < n; ++k) {
    const double* q = b.at(k);
    ContactSums& s = *b.sums[k];
    s.force += get3(q, WallBatch::kFx), ++s.contacts;
    if constexpr (kSpin) s.torque += get3(q, WallBatch::kTx);
  }
}

}  // namespace sg
