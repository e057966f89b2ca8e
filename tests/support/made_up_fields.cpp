#include "support/made_up_fields.h"

namespace sg::test {

FieldAccumulator made_up_fields(const FieldGrid& g, const MadeUpFields& m) {
  FieldAccumulator f(g, {0, 0, -9.81}, {0.05, 0.1, 0.2});
  std::vector<double> sums(f.sums().size(), 0.0);
  const int per = f.sums_per_cell();
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nu; ++i) {
      double* s = sums.data() + (static_cast<std::size_t>(k) * g.nu + i) * per;
      s[kSumGrains] = m.grains;
      s[kSumVz] = m.grains * m.vz(i, k);
      s[kSumVolume] = m.phi(i, k) * g.cell_volume(i) * kMadeUpSnapshots;
      s[kSumContacts] = m.grains * m.contacts(i, k);
      for (int e = 0; e < 3; ++e) s[kFieldSumsFixed + e] = m.grains * m.ff(i, k);
    }
  f.add_sums(sums, kMadeUpSnapshots);
  return f;
}

}  // namespace sg::test
