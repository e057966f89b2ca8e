// What the study reads off made-up time-averaged fields: horizontal profiles between cell rows, the mass
// flux through a plane (quasi-2D and axisymmetric), and the sum of several runs' fields.
#include "core/stats/field_measures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/physics/sphere.h"
#include "support/made_up_fields.h"

namespace sg {
namespace {

constexpr double kMeasureCell = 1e-3;  // m
constexpr double kThickness = 3e-3;    // m

// A 4 × 4 grid, x from −2 mm to 2 mm, z from −2 mm to 2 mm (rows centred at −1.5, −0.5, 0.5, 1.5 mm).
FieldGrid grid(bool axisymmetric = false) {
  FieldGrid g;
  g.axisymmetric = axisymmetric;
  g.u0 = axisymmetric ? 0.0 : -2e-3;
  g.z0 = -2e-3;
  g.cell = kMeasureCell;
  g.nu = 4, g.nz = 4;
  g.thickness = kThickness;
  return g;
}

using test::MadeUpFields;
FieldAccumulator made_up(const FieldGrid& g, const MadeUpFields& m) { return test::made_up_fields(g, m); }

MadeUpFields linear_in_z() {
  MadeUpFields m;
  m.phi = [](int, int k) { return 0.1 * (k + 1); };
  m.vz = [](int i, int k) { return -0.5 * (k + 1) - i; };
  m.contacts = [](int, int k) { return 4.0 - k; };
  m.ff = [](int, int k) { return 0.25 * k; };
  return m;
}

TEST(FieldMeasures, HorizontalProfileAtARowCentreIsThatRow) {
  const FieldAccumulator f = made_up(grid(), linear_in_z());
  const std::vector<ProfilePoint> p = horizontal_profile(f, 0.5e-3, 1, 20);  // the centre of row 2
  ASSERT_EQ(p.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(p[i].u, -1.5e-3 + i * kMeasureCell);
    EXPECT_TRUE(p[i].valid);
    EXPECT_NEAR(p[i].packing, 0.3, 1e-12);
    EXPECT_NEAR(p[i].vz, -1.5 - i, 1e-12);
    EXPECT_NEAR(p[i].contacts, 2.0, 1e-12);
    EXPECT_NEAR(p[i].free_fall, 0.5, 1e-12);
  }
}

TEST(FieldMeasures, HorizontalProfileBetweenRowsInterpolatesAndClampsOutside) {
  const FieldAccumulator f = made_up(grid(), linear_in_z());
  // z = 0 is halfway between rows 1 and 2; a quarter of a cell above row 2's centre is 3/4 row 2.
  EXPECT_NEAR(horizontal_profile(f, 0.0, 1, 20)[0].vz, -1.25, 1e-12);
  EXPECT_NEAR(horizontal_profile(f, 0.0, 1, 20)[0].packing, 0.25, 1e-12);
  EXPECT_NEAR(horizontal_profile(f, 0.75e-3, 1, 20)[2].vz, 0.75 * -3.5 + 0.25 * -4.0, 1e-12);
  // Below the lowest centre and above the highest: that row alone.
  EXPECT_NEAR(horizontal_profile(f, -5e-3, 1, 20)[0].vz, -0.5, 1e-12);
  EXPECT_NEAR(horizontal_profile(f, 9e-3, 1, 20)[0].vz, -2.0, 1e-12);
  // Sparse cells in both rows leave the point without the per-grain means.
  MadeUpFields sparse = linear_in_z();
  sparse.grains = 5;
  const std::vector<ProfilePoint> p = horizontal_profile(made_up(grid(), sparse), 0.0, 1, 20);
  EXPECT_FALSE(p[0].valid);
  EXPECT_NEAR(p[0].packing, 0.25, 1e-12) << "the packing needs no samples";
}

TEST(FieldMeasures, HorizontalProfileTakesTheOneWellSampledRow) {
  // Below z = 0 only the columns over the outlet have grains (i = 1, 2); beside it, z = 0 is the plate
  // with the bed on it, so the row above alone gives the point.
  MadeUpFields m = linear_in_z();
  FieldAccumulator f = made_up(grid(), m);
  std::vector<double> sums = f.sums();
  for (int i : {0, 3})
    for (int k : {0, 1})
      for (int q = 0; q < f.sums_per_cell(); ++q)
        sums[(static_cast<std::size_t>(k) * 4 + i) * f.sums_per_cell() + q] = 0;
  FieldAccumulator plate(grid(), {0, 0, -9.81}, {0.05, 0.1, 0.2});
  plate.add_sums(sums, test::kMadeUpSnapshots);
  const std::vector<ProfilePoint> p = horizontal_profile(plate, 0.0, 1, 20);
  EXPECT_TRUE(p[0].valid);
  EXPECT_NEAR(p[0].vz, -1.5, 1e-12) << "row 2 alone";
  EXPECT_NEAR(p[0].packing, 0.3, 1e-12);
  EXPECT_NEAR(p[1].vz, -2.25, 1e-12) << "over the outlet both rows";
}

TEST(FieldMeasures, PlaneMassFluxSumsPhiRhoVzOverTheColumns) {
  const FieldAccumulator f = made_up(grid(), linear_in_z());
  const double rho = 2500;
  // Row 2 (z = 0.5 mm): Σ_i −ρ φ v_z Δx T with φ = 0.3, v_z = −1.5 − i.
  double expected = 0;
  for (int i = 0; i < 4; ++i) expected += rho * 0.3 * (1.5 + i) * kMeasureCell * kThickness;
  EXPECT_NEAR(plane_mass_flux(f, 0.5e-3, rho), expected, 1e-12 * expected);
  // z = 0: the mean of rows 1 and 2 of φ v_z.
  double at_zero = 0;
  for (int i = 0; i < 4; ++i) at_zero += rho * 0.5 * (0.2 * (1.0 + i) + 0.3 * (1.5 + i)) * kMeasureCell * kThickness;
  EXPECT_NEAR(plane_mass_flux(f, 0.0, rho), at_zero, 1e-12 * at_zero);
}

TEST(FieldMeasures, AxisymmetricFluxUsesTheAnnuli) {
  MadeUpFields m = linear_in_z();
  m.phi = [](int, int) { return 0.5; };
  m.vz = [](int, int) { return -2.0; };
  const FieldAccumulator f = made_up(grid(true), m);
  // Σ ρ φ |v_z| 2π r Δr over rings of 1 mm out to 4 mm = ρ φ |v_z| π R².
  const double expected = 1000 * 0.5 * 2.0 * kPi * 4e-3 * 4e-3;
  EXPECT_NEAR(plane_mass_flux(f, 0.0, 1000), expected, 1e-12 * expected);
}

TEST(FieldMeasures, SummedFieldsAreOneRunOfAllSnapshots) {
  MadeUpFields slow = linear_in_z(), fast = linear_in_z();
  fast.vz = [](int, int) { return -3.0; };
  slow.vz = [](int, int) { return -1.0; };
  fast.grains = 300;  // three times the grains: the mean is weighted by the samples
  const FieldAccumulator a = made_up(grid(), slow), b = made_up(grid(), fast);
  const FieldAccumulator sum = summed_fields({&a, &b});
  EXPECT_EQ(sum.snapshots(), 20u);
  EXPECT_NEAR(sum.cell(1, 1).vz, (100 * -1.0 + 300 * -3.0) / 400, 1e-12);
  EXPECT_NEAR(sum.cell(1, 1).packing_fraction, 0.2, 1e-12) << "same φ in both: the mean over 20 snapshots";
  EXPECT_DOUBLE_EQ(sum.cell(1, 1).samples, 400);
  FieldGrid other = grid();
  other.nz = 5;
  const FieldAccumulator c(other, {0, 0, -9.81}, {0.05, 0.1, 0.2});
  EXPECT_THROW(summed_fields({&a, &c}), std::invalid_argument);
  EXPECT_THROW(summed_fields({}), std::invalid_argument);
}

}  // namespace
}  // namespace sg
