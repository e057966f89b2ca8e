// The CPU force loop's pairs in lanes. The touching pairs of a run of half-list rows are gathered (their
// rows and springs), their grains' records (grain_rows.h) are turned into lanes in registers, the
// shared per-pair physics (touching_grains and touching_pair, grain_forces.h) evaluates kPairLanes of
// them side by side as Lanes (core/physics/lanes.h), and their
// forces are then summed into the grains exactly in the order of a pair-by-pair loop: row by row, each
// row's pairs in list order, its owner's sum at the row's end. A lane computes the scalar law's IEEE
// operations, so the forces, the springs and the order of every sum are those of the pair-by-pair
// loop: the same bits, for any thread count and any lane width.
//
// Only the force loop (cpu_forces.cpp) and the tests of its lanes include this file: kPairLanes
// follows the instruction set the file is compiled for (SANDGLASS_NATIVE).
#pragma once

#include <cstdint>
#include <vector>

#include "core/backend/cpu/contact_sums.h"
#include "core/backend/cpu/grain_rows.h"
#include "core/backend/grain_forces.h"
#include "core/physics/lanes.h"

namespace sg {

// Contacts evaluated side by side: one register's worth of doubles where the build targets AVX-512 or
// AVX (SANDGLASS_NATIVE), else two. The law alone, on one core of an AMD EPYC (Zen 4), ns a contact:
// scalar 26.5; AVX-512 with 8 lanes 6.8; AVX2 with 4 lanes 14.0; SSE2 with 2 lanes 20.2.
#if defined(__AVX512F__)
inline constexpr int kPairLanes = 8;
#elif defined(__AVX__)
inline constexpr int kPairLanes = 4;
#else
inline constexpr int kPairLanes = 2;
#endif
using PairLanes = Lanes<kPairLanes>;

// Contacts gathered for the lanes, n of them, in blocks of kPairLanes: a block holds each column's
// kPairLanes values side by side, so that a lane load is one contiguous load, and a contact's columns
// are at fixed offsets from one address (at(k)[c * kPairLanes]), so that gathering it needs one
// pointer, not one per column.
template <int kColumns>
struct LaneColumns {
  static constexpr int kStride = kPairLanes;  // doubles between a contact's columns
  std::vector<double> data;
  int n = 0, capacity = 0;

  // Contact k's column 0; its column c is at [c * kStride].
  double* at(int k) {
    return data.data() + static_cast<std::size_t>(k / kPairLanes) * (kColumns * kPairLanes) + k % kPairLanes;
  }
  // Room for `more` contacts past n, the ones gathered so far kept (blocks only append); returns true
  // where it grew.
  bool grow(int more) {
    if (n + more <= capacity) return false;
    capacity = (2 * (n + more) + kPairLanes - 1) / kPairLanes * kPairLanes;
    data.resize(static_cast<std::size_t>(capacity) * kColumns);
    return true;
  }
  // The last block's contacts past n get contact 0's columns [0, last), so its idle lanes compute on
  // numbers (their results are dropped).
  void pad(int last) {
    for (int k = n; k % kPairLanes != 0; ++k)
      for (int c = 0; c < last; ++c) at(k)[c * kStride] = at(0)[c * kStride];
  }
};

namespace pair_lanes_detail {
// Lanes of column c of the block of contacts [k, k + kPairLanes), k a multiple of kPairLanes.
template <class Batch>
inline PairLanes lanes_of(Batch& b, int c, int k) {
  return load_lanes<PairLanes>(b.at(k) + c * Batch::kStride);
}
template <class Batch>
inline Vec3<PairLanes> lanes3_of(Batch& b, int c, int k) {
  return {lanes_of(b, c, k), lanes_of(b, c + 1, k), lanes_of(b, c + 2, k)};
}
template <class Batch>
inline void store3(Batch& b, int c, int k, const Vec3<PairLanes>& v) {
  double* p = b.at(k) + c * Batch::kStride;
  store_lanes(p, v.x), store_lanes(p + Batch::kStride, v.y), store_lanes(p + 2 * Batch::kStride, v.z);
}
// Columns c, c + 1, c + 2 of a contact (p = at(k)) set to v.
inline void put3(double* p, int c, const Vec3<double>& v) {
  constexpr int s = kPairLanes;
  p[c * s] = v.x, p[(c + 1) * s] = v.y, p[(c + 2) * s] = v.z;
}
inline Vec3<double> get3(const double* p, int c) {
  constexpr int s = kPairLanes;
  return {p[c * s], p[(c + 1) * s], p[(c + 2) * s]};
}
// Readies a batch's n contacts for the lanes: room for a whole last block, padded (its outputs start
// at column kFx). False where there are none.
template <class Batch>
inline bool ready_for_lanes(Batch& b) {
  if (b.n == 0) return false;
  b.reserve(kPairLanes);
  b.pad(Batch::kFx);
  return true;
}
// Rounds h, h/2 … 1 of a W × W transpose in registers: rows i and i + h (i without bit h) become
// their h-blocks interleaved (two-source shuffles); after the round h = 1, row c holds column c.
template <int W, int h>
inline void shuffle_round(PairLanes::Vector* v) {
  using V = PairLanes::Vector;
  using Index = typename LaneMask<W>::Bits;
  Index lo, hi;
#pragma GCC unroll 8
  for (int l = 0; l < W; ++l) lo[l] = (l & h) ? W + l - h : l, hi[l] = (l & h) ? W + l : l + h;
#pragma GCC unroll 8
  for (int i = 0; i < W; ++i)
    if ((i & h) == 0) {
      const V a = v[i], b = v[i + h];
      v[i] = __builtin_shuffle(a, b, lo), v[i + h] = __builtin_shuffle(a, b, hi);
    }
  if constexpr (h > 1) shuffle_round<W, h / 2>(v);
}
// Words [0, kWords) of the kPairLanes records rec[0 …) (RowGrain, 64-byte aligned) as lanes, out[c][l]
// = rec[l][c] (out: 16): a block of kPairLanes words of each record is one load, the blocks are
// transposed in registers. Copying word by word into columns took a load and a store per word: the
// force loop took 10 % longer (docs/benchmarks.md). Inlined, so that every shuffle's pattern is a
// constant.
template <int kWords>
__attribute__((always_inline)) inline void records_to_lanes(const double* const* rec, PairLanes* out) {
  constexpr int W = kPairLanes;
  using V = PairLanes::Vector;
#pragma GCC unroll 8
  for (int g = 0; g * W < kWords; ++g) {
    V v[W];
#pragma GCC unroll 8
    for (int l = 0; l < W; ++l) __builtin_memcpy(&v[l], rec[l] + g * W, sizeof(V));
    if constexpr (W > 1) shuffle_round<W, W / 2>(v);
#pragma GCC unroll 8
    for (int c = 0; c < W; ++c) out[g * W + c] = PairLanes(v[c]);
  }
}
// Lane l of `pm` set to the pair p.
inline void set_lane(PairMaterial<PairLanes>& pm, int l, const PairMaterial<double>& p) {
  pm.effective_youngs[l] = p.effective_youngs, pm.effective_shear[l] = p.effective_shear;
  pm.damping_beta[l] = p.damping_beta, pm.friction[l] = p.friction;
  pm.normal_damping[l] = p.normal_damping, pm.tangential_damping[l] = p.tangential_damping;
}
}  // namespace pair_lanes_detail

// The pair law's springs (m) and outputs (N, N m), one column each; its other inputs come from the
// grains' records (grain_rows.h), straight into lanes.
struct PairColumns {
  enum Column { kSx, kSy, kSz, kFx, kFy, kFz, kTix, kTiy, kTiz, kTjx, kTjy, kTjz, kColumns };
};

// One thread's touching pairs of the rows it has gathered but not yet summed, in columns.
struct PairBatch : PairColumns, LaneColumns<PairColumns::kColumns> {
  struct Row {
    int q;           // the owner's row (its place in the slab order, the sums' index)
    int begin, end;  // its touching pairs [begin, end)
  };
  std::vector<Row> rows;
  std::vector<std::int32_t> owner, partner, entry;  // each pair's rows (grain_rows.h) and its entry of its row
  std::vector<Vec3<double>*> spring;                // its spring in the list

  // Room for `more` pairs past n; the pairs gathered so far are kept.
  void reserve(int more) {
    if (grow(more)) owner.resize(capacity), partner.resize(capacity), entry.resize(capacity), spring.resize(capacity);
  }
  void clear() { rows.clear(), n = 0; }
};

// Row q of `list` (its grain's and its partners' records in `rows`): its touching pairs into the
// batch's columns; the springs of pairs that touched at the last evaluation and no longer do are
// dropped (the contact opened).
template <bool kFriction, bool kSpin, bool kPlanar>
void gather_touching(GrainRows& rows, NeighborList& list, int q, PairBatch& b) {
  using pair_lanes_detail::put3;
  const std::int64_t first = list.offset[q];
  const int count = static_cast<int>(list.offset[q + 1] - first);
  b.reserve(count);
  const RowGrain& own = rows.grain[q];
  const int begin = b.n;
  // The touching entries, without a branch on each (they touch or not at random). The arrays in
  // locals: the stores below cannot then make the compiler read them again.
  const RowGrain* __restrict grain = rows.grain.data();
  const std::int32_t* __restrict partner = rows.partner_row.data() + first;
  std::uint8_t* __restrict touched = rows.touched.data() + first;
  std::int32_t* __restrict entry = b.entry.data();
  Vec3<double>* __restrict spring = list.spring.data() + first;
  int n = begin;
  for (int e = 0; e < count; ++e) {
    const RowGrain& p = grain[partner[e]];
    const Vec3<double> d{own.x.x - p.x.x, kPlanar ? 0.0 : own.x.y - p.x.y, own.x.z - p.x.z};
    const double dist2 = glm::dot(d, d);
    const double reach = own.radius + p.radius;
    // spheres_touch() without its branches.
    const bool touch = !((dist2 >= reach * reach) | (dist2 == 0.0));
    entry[n] = e;
    n += touch;
    if constexpr (kFriction) {
      // A contact that opened drops its spring (−0 becomes +0, as the scalar loop's store makes it).
      // That is rare in a step, so the branch is nearly always predicted; a pair that did not touch
      // before has a zero spring already (GrainRows::touched).
      if (__builtin_expect(touched[e] > touch, 0)) spring[e] = Vec3<double>{0, 0, 0};
      touched[e] = touch;
    }
  }
  // Their rows and springs.
  for (int k = begin; k < n; ++k) {
    const int e = entry[k];
    b.owner[k] = q, b.partner[k] = partner[e], b.spring[k] = spring + e;
    put3(b.at(k), PairBatch::kSx, kFriction ? spring[e] : Vec3<double>{0, 0, 0});
  }
  b.n = n;
  b.rows.push_back({q, begin, n});
}

// Evaluates pairs [0, n) of `b`, kPairLanes at a time, and writes their springs back into the list.
// The last block is padded with copies of pair 0, whose results are dropped.
template <bool kFriction, bool kSpin>
void evaluate_pairs(const GrainRows& rows, const GrainForceModel<double>& model, PairBatch& b) {
  using L = PairLanes;
  using pair_lanes_detail::lanes3_of;
  using pair_lanes_detail::store3;
  if (!pair_lanes_detail::ready_for_lanes(b)) return;
  const int n = b.n;
  const bool one_material = model.n_materials == 1;
  // The record words each side needs: centre, radius, velocity, mass, and the spin where it is read.
  constexpr int kWords = kSpin ? 11 : 8;
  PairMaterial<L> pm;
  if (one_material)
    for (int l = 0; l < kPairLanes; ++l) pair_lanes_detail::set_lane(pm, l, model.grain_pairs[0]);
  for (int k = 0; k < n; k += kPairLanes) {
    const double* own[kPairLanes];
    const double* par[kPairLanes];
    for (int l = 0; l < kPairLanes; ++l) {
      const int p = k + l < n ? k + l : 0;
      own[l] = &rows.grain[b.owner[p]].x.x, par[l] = &rows.grain[b.partner[p]].x.x;
    }
    L gi[16], gj[16];
    pair_lanes_detail::records_to_lanes<kWords>(own, gi);
    pair_lanes_detail::records_to_lanes<kWords>(par, gj);
    if (!one_material)
      for (int l = 0; l < kPairLanes; ++l) {
        const int mi = static_cast<int>(own[l][11]), mj = static_cast<int>(par[l][11]);
        pair_lanes_detail::set_lane(pm, l, model.grain_pairs[mi * model.n_materials + mj]);
      }
    const Vec3<L> d{gi[0] - gj[0], gi[1] - gj[1], gi[2] - gj[2]};
    const L ri = gi[3], mi = gi[7], rj = gj[3], mj = gj[7];
    const Vec3<L> vi{gi[4], gi[5], gi[6]}, vj{gj[4], gj[5], gj[6]};
    Vec3<L> wi{0, 0, 0}, wj{0, 0, 0};
    if constexpr (kSpin) wi = Vec3<L>{gi[8], gi[9], gi[10]}, wj = Vec3<L>{gj[8], gj[9], gj[10]};
    ContactPoint<L> c;
    touching_grains<L, kSpin>(d, glm::dot(d, d), vi, wi, ri, mi, vj, wj, rj, mj, c);
    Vec3<L> spring = lanes3_of(b, PairBatch::kSx, k), force, torque_i{0, 0, 0}, torque_j{0, 0, 0};
    touching_pair<L, kFriction, kSpin>(c, pm, rj, L(model.dt), model.clamp_normal, spring, force, torque_i, torque_j);
    store3(b, PairBatch::kFx, k, force), store3(b, PairBatch::kTix, k, torque_i),
        store3(b, PairBatch::kTjx, k, torque_j);
    if constexpr (kFriction)
      for (int l = 0; l < kPairLanes && k + l < n; ++l)
        *b.spring[k + l] = Vec3<double>{spring.x[l], spring.y[l], spring.z[l]};
  }
}

// The evaluated pairs of `b` into the sums (indexed by row), row by row in the order the
// scalar loop had them: each pair's −F and torque on its partner at once, the row's own sum added to
// its owner at the row's end.
inline void sum_pairs(PairBatch& b, ContactSums* sums) {
  using pair_lanes_detail::get3;
  for (const PairBatch::Row& row : b.rows) {
    Vec3<double> force{0, 0, 0}, torque{0, 0, 0};
    for (int k = row.begin; k < row.end; ++k) {
      const double* p = b.at(k);
      const Vec3<double> f = get3(p, PairBatch::kFx);
      force += f, torque += get3(p, PairBatch::kTix);
      ContactSums& s = sums[b.partner[k]];
      s.force += -f, s.torque += get3(p, PairBatch::kTjx), s.contacts += 1;
    }
    if (row.end > row.begin) {
      ContactSums& s = sums[row.q];
      s.force += force, s.torque += torque, s.contacts += row.end - row.begin;
    }
  }
}

}  // namespace sg
