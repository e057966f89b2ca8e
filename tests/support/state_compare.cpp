// The helpers of state_compare.h.
#include "support/state_compare.h"

#include <cstring>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace sg::test {

double max_position_difference(const ParticleView& a, const ParticleView& b) {
  std::map<int, std::size_t> at;
  for (std::size_t i = 0; i < b.count; ++i) at[b.id[i]] = i;
  double worst = 0;
  for (std::size_t i = 0; i < a.count; ++i) {
    const std::size_t j = at.at(a.id[i]);
    const double d = std::sqrt(std::pow(a.x[i] - b.x[j], 2) + std::pow(a.y[i] - b.y[j], 2) +
                               std::pow(a.z[i] - b.z[j], 2));
    worst = std::max(worst, d / (2 * a.radius[i]));
  }
  return worst;
}

::testing::AssertionResult same_values(const ParticleView& a, const ParticleView& b) {
  if (a.count != b.count) return ::testing::AssertionFailure() << "counts " << a.count << " vs " << b.count;
  const std::pair<const double*, const double*> fields[] = {{a.x, b.x},   {a.y, b.y},   {a.z, b.z},
                                                            {a.vx, b.vx}, {a.vy, b.vy}, {a.vz, b.vz},
                                                            {a.wx, b.wx}, {a.wy, b.wy}, {a.wz, b.wz}};
  for (std::size_t f = 0; f < 9; ++f)
    for (std::size_t i = 0; i < a.count; ++i)
      if (fields[f].first[i] != fields[f].second[i])
        return ::testing::AssertionFailure()
               << "field " << f << " of grain " << i << ": " << fields[f].first[i] << " vs " << fields[f].second[i];
  return ::testing::AssertionSuccess();
}

double max_spin(const ParticleView& v) {
  double worst = 0;
  for (std::size_t i = 0; i < v.count; ++i)
    worst = std::max(worst, std::abs(v.wx[i]) + std::abs(v.wy[i]) + std::abs(v.wz[i]));
  return worst;
}

void expect_same_bits(const ParticleView& a, const ParticleView& b, int replica) {
  ASSERT_EQ(a.count, b.count) << "replica " << replica;
  const double* const pa[] = {a.x, a.y, a.z, a.vx, a.vy, a.vz, a.wx, a.wy, a.wz, a.fx, a.fy, a.fz, a.radius, a.mass};
  const double* const pb[] = {b.x, b.y, b.z, b.vx, b.vy, b.vz, b.wx, b.wy, b.wz, b.fx, b.fy, b.fz, b.radius, b.mass};
  for (int f = 0; f < 14; ++f)
    EXPECT_EQ(std::memcmp(pa[f], pb[f], a.count * sizeof(double)), 0) << "replica " << replica << " field " << f;
  EXPECT_EQ(std::memcmp(a.id, b.id, a.count * sizeof(std::int32_t)), 0) << "replica " << replica;
  EXPECT_EQ(std::memcmp(a.contacts, b.contacts, a.count * sizeof(std::int32_t)), 0) << "replica " << replica;
}

void expect_same_series(const std::vector<TimeSeriesRow>& a, const std::vector<TimeSeriesRow>& b, int replica) {
  ASSERT_EQ(a.size(), b.size()) << "replica " << replica;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].time, b[k].time);
    EXPECT_EQ(a[k].grains_in_hopper, b[k].grains_in_hopper) << "replica " << replica << " row " << k;
    EXPECT_EQ(a[k].discharged_grains, b[k].discharged_grains) << "replica " << replica << " row " << k;
    EXPECT_EQ(a[k].discharged_mass, b[k].discharged_mass) << "replica " << replica << " row " << k;
    EXPECT_EQ(a[k].kinetic_translational, b[k].kinetic_translational) << "replica " << replica << " row " << k;
    EXPECT_EQ(a[k].kinetic_rotational, b[k].kinetic_rotational) << "replica " << replica << " row " << k;
    EXPECT_EQ(a[k].mean_contacts, b[k].mean_contacts) << "replica " << replica << " row " << k;
  }
}

}  // namespace sg::test
