// Field accumulation on synthetic grain states with known averages.
#include <gtest/gtest.h>

#include <cmath>

#include "core/stats/fields.h"

namespace sg {
namespace {

// A state of n grains, all in one place, with given velocity, force and contacts.
struct FieldGrains {
  ParticleState s;
  void add(double x, double y, double z, Vec3<double> v, Vec3<double> force, int contacts, double r = 0.002,
           double m = 1e-4) {
    const std::size_t i = s.size();
    s.resize(i + 1);
    s.x[i] = x, s.y[i] = y, s.z[i] = z;
    s.vx[i] = v.x, s.vy[i] = v.y, s.vz[i] = v.z;
    s.fx[i] = force.x, s.fy[i] = force.y, s.fz[i] = force.z;
    s.radius[i] = r, s.mass[i] = m, s.contacts[i] = contacts, s.id[i] = static_cast<int>(i);
  }
};

FieldGrid grid_2d() {
  FieldGrid g;
  g.u0 = -0.01, g.z0 = 0.0, g.cell = 0.01, g.nu = 2, g.nz = 2, g.thickness = 0.012;
  return g;
}

TEST(Fields, AveragesAndFreeFallShareInACell) {
  const Vec3<double> gravity{0, 0, -9.81};
  FieldAccumulator f(grid_2d(), gravity, {0.05, 0.1, 0.5});
  FieldGrains g;
  const double m = 1e-4;
  g.add(0.005, 0.006, 0.005, {0, 0, -1.0}, m * gravity, 0);                              // free fall
  g.add(0.006, 0.006, 0.006, {0, 0, -0.5}, m * gravity + Vec3<double>{0, 0, 0.3 * 9.81 * m}, 1);  // |a−g| = 0.3 g
  g.add(0.007, 0.006, 0.007, {0.2, 0, 0.0}, Vec3<double>{0, 0, 0}, 4);                 // at rest on others: a = 0
  g.add(-0.005, 0.006, 0.015, {0, 0, 0}, Vec3<double>{0, 0, 0}, 3);                    // another cell
  g.add(0.5, 0.006, 0.5, {0, 0, 0}, Vec3<double>{0, 0, 0}, 3);                         // outside the grid
  f.add(make_host_view(g.s));
  f.add(make_host_view(g.s));
  const CellAverages c = f.cell(1, 0);
  EXPECT_EQ(c.samples, 6);
  EXPECT_NEAR(c.vz, -0.5, 1e-12);
  EXPECT_NEAR(c.vx, 0.2 / 3, 1e-12);
  EXPECT_NEAR(c.speed, (1.0 + 0.5 + 0.2) / 3, 1e-12);
  EXPECT_NEAR(c.contacts, 5.0 / 3, 1e-12);
  EXPECT_NEAR(c.free_fall[0], 1.0 / 3, 1e-12);  // ε = 0.05: only the contact-free grain
  EXPECT_NEAR(c.free_fall[1], 1.0 / 3, 1e-12);  // ε = 0.1: still only it
  EXPECT_NEAR(c.free_fall[2], 2.0 / 3, 1e-12);  // ε = 0.5: the lightly touched one too
  EXPECT_NEAR(c.no_contact, 1.0 / 3, 1e-12);
  // Packing fraction: three grains of volume 4/3 π r³ per snapshot in a 1 cm × 1 cm × 12 mm cell.
  EXPECT_NEAR(c.packing_fraction, 3 * 4.0 / 3.0 * M_PI * 8e-9 / (1e-4 * 0.012), 1e-12);
  EXPECT_EQ(f.cell(0, 1).samples, 2);
  EXPECT_EQ(f.cell(0, 0).samples, 0);
}

TEST(Fields, AxisymmetricGridUsesRadiusAndAnnulusVolume) {
  FieldGrid g;
  g.axisymmetric = true, g.u0 = 0, g.z0 = 0, g.cell = 0.01, g.nu = 3, g.nz = 1;
  FieldAccumulator f(g, {0, 0, -9.81}, {0.1});
  FieldGrains s;
  // Two grains at r = 0.015 on opposite sides, moving outwards at 1 m/s.
  s.add(0.015, 0.0, 0.005, {1, 0, 0}, {0, 0, 0}, 2);
  s.add(-0.015, 0.0, 0.005, {-1, 0, 0}, {0, 0, 0}, 2);
  f.add(make_host_view(s.s));
  const CellAverages c = f.cell(1, 0);
  EXPECT_EQ(c.samples, 2);
  EXPECT_NEAR(c.vx, 1.0, 1e-12);  // radial
  EXPECT_NEAR(g.cell_volume(1), M_PI * (0.02 * 0.02 - 0.01 * 0.01) * 0.01, 1e-15);
}

TEST(Fields, CsvHasOneRowPerCellAndAColumnPerEpsilon) {
  FieldAccumulator f(grid_2d(), {0, 0, -9.81}, {0.05, 0.1});
  const std::string csv = fields_csv(f);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "x_m,z_m,samples,mean_vx_m_s,mean_vz_m_s,mean_speed_m_s,packing_fraction,contacts_per_grain,"
            "free_fall_fraction_eps_0.05,free_fall_fraction_eps_0.1,no_contact_fraction");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4);
}

}  // namespace
}  // namespace sg
