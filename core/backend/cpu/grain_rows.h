// What the CPU pair loop reads of each grain, copied once a step into the half list's row order (its
// slab order, half_list.h) and packed in one record, so that a partner costs one or two cache lines
// where the grain arrays spread it over eleven, and the rows of a slab, which are neighbours in space,
// are neighbours in memory. Each list entry
// also names its partner by row, and says whether the pair touched at the last evaluation, so that
// the loop reads the springs of touching pairs only.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

#include "core/backend/grain_motion.h"
#include "core/neighbor/neighbor_list.h"
#include "core/state/grain_arrays.h"

namespace sg {

// A grain as the pair loop reads it: centre (position_of: y is 0 in a plane), m, radius, m, velocity
// (velocity_of), m/s, mass, kg, spin (spin_of), rad/s, and material (an index, exact in a double).
// 16 words, so that kPairLanes records are a whole number of kPairLanes × kPairLanes blocks for any
// lane width (cpu_pair_lanes.h turns them into lanes); the contact test reads words 0–3 alone, one
// cache line.
struct alignas(64) RowGrain {
  Vec3<double> x;
  double radius;
  Vec3<double> v;
  double mass;
  Vec3<double> w;
  double material;
  double inverse_mass, inverse_inertia;  // as the kicks use them (inverse_mass, grain_motion.h)
  double unused[2];
};
static_assert(sizeof(RowGrain) == 128, "a record is two aligned lines");

struct GrainRows {
  std::vector<RowGrain> grain;  // (rows)
  // Each entry's partner, by row, and 1 where its pair touched at the last evaluation; 0 says that its
  // spring is zero (all bits), which the force loop keeps true.  (entries each)
  std::vector<std::int32_t> partner_row;
  std::vector<std::uint8_t> touched;

  // Sets the entries' rows and flags from `list` (a half list with its rows in slab order), after it
  // is built or restored: a pair touched where its spring is not zero.
  void index(const NeighborList& list, int threads) {
    const std::size_t n = list.row_of.size();
    const std::int64_t entries = static_cast<std::int64_t>(list.entries());
    grain.resize(n);
    partner_row.resize(entries), touched.resize(entries);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::int64_t e = 0; e < entries; ++e) {
      partner_row[e] = list.row_of[list.partner[e]];
      std::uint64_t s[3];
      std::memcpy(s, &list.spring[e], sizeof s);
      touched[e] = (s[0] | s[1] | s[2]) != 0;
    }
  }
  // Grain i of `g` into row q, after the rows are indexed: its vectors as the step variant reads them,
  // and what does not change between rebuilds.
  template <bool kSpin, bool kPlanar>
  void put(const GrainArrays<double>& g, int i, int q, bool rotation) {
    RowGrain& r = grain[q];
    r.radius = g.radius[i], r.mass = g.mass[i], r.material = g.material[i];
    const InverseMass<double> inv = inverse_mass<double, kSpin>(g.mass[i], g.radius[i], rotation);
    r.inverse_mass = inv.mass, r.inverse_inertia = inv.inertia;
    put_motion<kSpin, kPlanar>(g, i, q);
  }
  // Its centre, velocity and spin only: at every step.
  template <bool kSpin, bool kPlanar>
  void put_motion(const GrainArrays<double>& g, int i, int q) {
    RowGrain& r = grain[q];
    r.x = position_of<kPlanar>(g, i), r.v = velocity_of<kPlanar>(g, i), r.w = spin_of<kSpin, kPlanar>(g, i);
  }
};

}  // namespace sg
