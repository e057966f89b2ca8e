#include "core/stats/field_measures.h"

#include <cmath>
#include <stdexcept>

namespace sg {

namespace {

// The two cell rows around height z and the weight of the upper one: z = (1 − t) z_lo + t z_hi.
struct RowPair {
  int lo = 0, hi = 0;
  double t = 0;
};

RowPair rows_around(const FieldGrid& g, double z) {
  const double s = (z - g.z0) / g.cell - 0.5;  // z in units of cells from the lowest row's centre
  RowPair p;
  if (!(s > 0) || g.nz == 1) return p;  // at or below the lowest centre (NaN too): that row alone
  if (s >= g.nz - 1) {
    p.lo = p.hi = g.nz - 1;
    return p;
  }
  p.lo = static_cast<int>(std::floor(s));
  p.hi = p.lo + 1;
  p.t = s - p.lo;
  return p;
}

// Horizontal cross-section of column i, m²: cell volume / cell height.
double column_area(const FieldGrid& g, int i) { return g.cell_volume(i) / g.cell; }

bool same_grid(const FieldGrid& a, const FieldGrid& b) {
  return a.axisymmetric == b.axisymmetric && a.u0 == b.u0 && a.z0 == b.z0 && a.cell == b.cell && a.nu == b.nu &&
         a.nz == b.nz && a.thickness == b.thickness;
}

}  // namespace

double bulk_density(const FieldAccumulator& f, const Scene& s) {
  const FieldGrid& g = f.grid();
  double sum = 0;
  int n = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nu; ++i) {
      const CellAverages c = f.cell(i, k);
      if (g.z_centre(k) > 2 * g.cell && std::abs(g.u_centre(i)) > s.hopper->outlet_width &&
          c.samples >= s.statistics.min_samples * 5 && c.packing_fraction > 0.3)
        sum += c.packing_fraction, ++n;
    }
  return n ? sum / n * s.materials[s.hopper->grain_material].density : 0.0;
}

std::vector<ProfilePoint> horizontal_profile(const FieldAccumulator& f, double z, int epsilon_index,
                                             double min_samples) {
  const FieldGrid& g = f.grid();
  const RowPair rows = rows_around(g, z);
  std::vector<ProfilePoint> out(static_cast<std::size_t>(g.nu));
  for (int i = 0; i < g.nu; ++i) {
    const CellAverages a = f.cell(i, rows.lo), b = f.cell(i, rows.hi);
    // Where one of the two cells is sparse (beside the outlet, z = 0 has the bottom plate below it and
    // the bed above), the other one alone gives the point.
    const bool va = a.samples >= min_samples, vb = b.samples >= min_samples;
    const double t = va && vb ? rows.t : (vb ? 1.0 : 0.0);
    auto mix = [t](double lo, double hi) { return (1 - t) * lo + t * hi; };
    ProfilePoint& p = out[static_cast<std::size_t>(i)];
    p.u = g.u_centre(i);
    p.valid = va || vb;
    p.packing = p.valid ? mix(a.packing_fraction, b.packing_fraction)
                        : (1 - rows.t) * a.packing_fraction + rows.t * b.packing_fraction;
    if (!p.valid) continue;
    p.vz = mix(a.vz, b.vz);
    p.contacts = mix(a.contacts, b.contacts);
    p.free_fall = mix(a.free_fall.at(epsilon_index), b.free_fall.at(epsilon_index));
  }
  return out;
}

double plane_mass_flux(const FieldAccumulator& f, double z, double grain_density) {
  const FieldGrid& g = f.grid();
  const RowPair rows = rows_around(g, z);
  double flux = 0;  // kg/s, downward positive
  for (int i = 0; i < g.nu; ++i) {
    const CellAverages a = f.cell(i, rows.lo), b = f.cell(i, rows.hi);
    const double phi_vz = (1 - rows.t) * a.packing_fraction * a.vz + rows.t * b.packing_fraction * b.vz;
    flux -= grain_density * phi_vz * column_area(g, i);
  }
  return flux;
}

FieldAccumulator summed_fields(const std::vector<const FieldAccumulator*>& parts) {
  if (parts.empty() || !parts[0]) throw std::invalid_argument("summed_fields: no fields to sum");
  const FieldAccumulator& first = *parts[0];
  FieldAccumulator sum(first.grid(), first.gravity(), first.epsilons());
  for (std::size_t p = 0; p < parts.size(); ++p) {
    if (!parts[p] || !same_grid(parts[p]->grid(), first.grid()) || parts[p]->epsilons() != first.epsilons())
      throw std::invalid_argument("summed_fields: part " + std::to_string(p) +
                                  " has another grid or other free-fall tolerances than part 0");
    sum.add_sums(parts[p]->sums(), static_cast<double>(parts[p]->snapshots()));
  }
  return sum;
}

}  // namespace sg
