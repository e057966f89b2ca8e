// The CPU force loop's pairs in lanes. The touching pairs of a run of half-list rows are gathered into
// columns (one array per input of the law), the shared per-pair physics (touching_grains and
// touching_pair, grain_forces.h) evaluates kPairLanes of them side by side as Lanes
// (core/physics/lanes.h), and their forces are then summed into the grains exactly in the order of a
// pair-by-pair loop: row by row, each row's pairs in list order, its owner's sum at the row's end. A
// lane computes the scalar law's IEEE operations, so the forces, the springs and the order of every
// sum are those of the pair-by-pair loop: the same bits, for any thread count and any lane width.
#pragma once

#include <cstdint>
#include <vector>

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

// One thread's touching pairs of the rows it has gathered but not yet summed, in columns.
struct PairBatch {
  // The law's inputs (m, m/s, 1/s, kg; d = x_i − x_j) and outputs (N, N m), one column each.
  // clang-format off
  enum Column {
    kDx, kDy, kDz, kDist2, kVix, kViy, kViz, kWix, kWiy, kWiz, kRi, kMi,
    kVjx, kVjy, kVjz, kWjx, kWjy, kWjz, kRj, kMj, kSx, kSy, kSz,
    kFx, kFy, kFz, kTix, kTiy, kTiz, kTjx, kTjy, kTjz, kColumns
  };
  // clang-format on
  struct Row {
    int q;           // the owner's row (its place in the slab order, the sums' index)
    int begin, end;  // its touching pairs [begin, end)
  };
  std::vector<Row> rows;
  std::vector<std::int32_t> i, j, entry;  // each pair's grains and its entry of its row
  std::vector<Vec3<double>*> spring;      // its spring in the list
  std::vector<double> columns;            // column c of pair k at [c * capacity + k]
  int n = 0, capacity = 0;

  double* column(int c) { return columns.data() + static_cast<std::size_t>(c) * capacity; }
  // Room for `more` pairs past n; the pairs gathered so far are kept.
  void reserve(int more) {
    if (n + more <= capacity) return;
    const int grown = 2 * (n + more);
    std::vector<double> wider(static_cast<std::size_t>(kColumns) * grown);
    for (int c = 0; c < kColumns; ++c)
      for (int k = 0; k < n; ++k) wider[static_cast<std::size_t>(c) * grown + k] = column(c)[k];
    columns.swap(wider);
    capacity = grown;
    i.resize(grown), j.resize(grown), entry.resize(grown), spring.resize(grown);
  }
  void clear() { rows.clear(), n = 0; }
};

namespace pair_lanes_detail {
template <class V>
inline void put(double* const* col, int k, const V& v) {
  col[0][k] = v.x, col[1][k] = v.y, col[2][k] = v.z;
}
template <class L>
inline Vec3<L> load3(PairBatch& b, int c, int k) {
  return {load_lanes<L>(b.column(c) + k), load_lanes<L>(b.column(c + 1) + k), load_lanes<L>(b.column(c + 2) + k)};
}
template <class L>
inline void store3(PairBatch& b, int c, int k, const Vec3<L>& v) {
  store_lanes(b.column(c) + k, v.x), store_lanes(b.column(c + 1) + k, v.y), store_lanes(b.column(c + 2) + k, v.z);
}
}  // namespace pair_lanes_detail

// Row q (grain i) of `list`: its touching pairs into the batch's columns; the others' springs are
// dropped (the contact opened).
template <bool kFriction, bool kSpin, bool kPlanar>
void gather_touching(const GrainArrays<double>& g, int i, int q, const NeighborRow<double>& row, PairBatch& b) {
  using pair_lanes_detail::put;
  b.reserve(row.count);
  const Vec3<double> x = position_of<kPlanar>(g, i);
  const double r = g.radius[i];
  const int begin = b.n;
  // The touching entries, without a branch on each (they touch or not at random). The arrays in
  // locals: the stores below cannot then make the compiler read them again.
  const double* __restrict gx = g.x, * __restrict gy = g.y, * __restrict gz = g.z, * __restrict gr = g.radius;
  const std::int32_t* __restrict partner = row.partner;
  std::int32_t* __restrict entry = b.entry.data();
  Vec3<double>* __restrict spring = row.spring;
  int n = begin;
  for (int e = 0; e < row.count; ++e) {
    const int j = partner[e];
    const Vec3<double> d{x.x - gx[j], kPlanar ? 0.0 : x.y - gy[j], x.z - gz[j]};
    const double dist2 = glm::dot(d, d);
    const double reach = r + gr[j];
    // spheres_touch() without its branches: | and & of the comparisons, the spring kept or zeroed by
    // a mask of its bits.
    const bool touch = !((dist2 >= reach * reach) | (dist2 == 0.0));
    entry[n] = e;
    n += touch;
    if constexpr (kFriction) {
      const std::uint64_t keep = 0 - static_cast<std::uint64_t>(touch);
      std::uint64_t bits[3];
      __builtin_memcpy(bits, &spring[e], sizeof bits);
      bits[0] &= keep, bits[1] &= keep, bits[2] &= keep;
      __builtin_memcpy(&spring[e], bits, sizeof bits);
    }
  }
  // Their inputs, column by column.
  double* dcol[3] = {b.column(PairBatch::kDx), b.column(PairBatch::kDy), b.column(PairBatch::kDz)};
  double* vi[3] = {b.column(PairBatch::kVix), b.column(PairBatch::kViy), b.column(PairBatch::kViz)};
  double* wi[3] = {b.column(PairBatch::kWix), b.column(PairBatch::kWiy), b.column(PairBatch::kWiz)};
  double* vj[3] = {b.column(PairBatch::kVjx), b.column(PairBatch::kVjy), b.column(PairBatch::kVjz)};
  double* wj[3] = {b.column(PairBatch::kWjx), b.column(PairBatch::kWjy), b.column(PairBatch::kWjz)};
  double* sp[3] = {b.column(PairBatch::kSx), b.column(PairBatch::kSy), b.column(PairBatch::kSz)};
  const Vec3<double> v_i = velocity_of<kPlanar>(g, i), w_i = spin_of<kSpin, kPlanar>(g, i);
  for (int k = begin; k < n; ++k) {
    const int e = b.entry[k], j = row.partner[e];
    b.i[k] = i, b.j[k] = j, b.spring[k] = row.spring + e;
    const Vec3<double> d = x - position_of<kPlanar>(g, j);
    put(dcol, k, d);
    b.column(PairBatch::kDist2)[k] = glm::dot(d, d);
    put(vi, k, v_i), put(wi, k, w_i), put(vj, k, velocity_of<kPlanar>(g, j)), put(wj, k, spin_of<kSpin, kPlanar>(g, j));
    b.column(PairBatch::kRi)[k] = r, b.column(PairBatch::kMi)[k] = g.mass[i];
    b.column(PairBatch::kRj)[k] = g.radius[j], b.column(PairBatch::kMj)[k] = g.mass[j];
    put(sp, k, row.spring[e]);
  }
  b.n = n;
  b.rows.push_back({q, begin, n});
}

// Evaluates pairs [0, n) of `b`, kPairLanes at a time, and writes their springs back into the list.
// The columns are padded past n with copies of pair 0, whose results are dropped.
template <bool kFriction, bool kSpin>
void evaluate_pairs(const GrainArrays<double>& g, const GrainForceModel<double>& model, PairBatch& b) {
  using L = PairLanes;
  using pair_lanes_detail::load3;
  using pair_lanes_detail::store3;
  const int n = b.n;
  if (n == 0) return;
  b.reserve(kPairLanes);
  for (int c = 0; c < PairBatch::kFx; ++c)
    for (int k = n; k < n + kPairLanes - 1 && k < b.capacity; ++k) b.column(c)[k] = b.column(c)[0];
  const bool one_material = model.n_materials == 1;
  PairMaterial<L> pm;
  auto set_material = [&](int l, const PairMaterial<double>& p) {
    pm.effective_youngs[l] = p.effective_youngs, pm.effective_shear[l] = p.effective_shear;
    pm.damping_beta[l] = p.damping_beta, pm.friction[l] = p.friction;
    pm.normal_damping[l] = p.normal_damping, pm.tangential_damping[l] = p.tangential_damping;
  };
  if (one_material)
    for (int l = 0; l < kPairLanes; ++l) set_material(l, model.grain_pairs[0]);
  for (int k = 0; k < n; k += kPairLanes) {
    if (!one_material)
      for (int l = 0; l < kPairLanes; ++l) {
        const int p = k + l < n ? k + l : 0;
        set_material(l, model.grain_pairs[g.material[b.i[p]] * model.n_materials + g.material[b.j[p]]]);
      }
    const L ri = load_lanes<L>(b.column(PairBatch::kRi) + k), mi = load_lanes<L>(b.column(PairBatch::kMi) + k);
    const L rj = load_lanes<L>(b.column(PairBatch::kRj) + k), mj = load_lanes<L>(b.column(PairBatch::kMj) + k);
    ContactPoint<L> c;
    touching_grains<L, kSpin>(load3<L>(b, PairBatch::kDx, k), load_lanes<L>(b.column(PairBatch::kDist2) + k),
                              load3<L>(b, PairBatch::kVix, k), load3<L>(b, PairBatch::kWix, k), ri, mi,
                              load3<L>(b, PairBatch::kVjx, k), load3<L>(b, PairBatch::kWjx, k), rj, mj, c);
    Vec3<L> spring = load3<L>(b, PairBatch::kSx, k), force, torque_i{0, 0, 0}, torque_j{0, 0, 0};
    touching_pair<L, kFriction, kSpin>(c, pm, rj, L(model.dt), model.clamp_normal, spring, force, torque_i, torque_j);
    store3(b, PairBatch::kFx, k, force), store3(b, PairBatch::kTix, k, torque_i),
        store3(b, PairBatch::kTjx, k, torque_j);
    if constexpr (kFriction)
      for (int l = 0; l < kPairLanes && k + l < n; ++l)
        *b.spring[k + l] = Vec3<double>{spring.x[l], spring.y[l], spring.z[l]};
  }
}

}  // namespace sg
