// fields.csv read back as the heat map's grid: the same cells, values and mask as field_grid() of the
// accumulator that wrote it, for x–z and mirrored r–z fields; a broken file is named with its line.
#include "core/stats/fields_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "support/made_up_fields.h"

namespace sg {
namespace {

FieldAccumulator some_fields(bool axisymmetric) {
  FieldGrid g;
  g.u0 = axisymmetric ? 0.0 : -0.02, g.z0 = -0.004, g.cell = 0.004, g.nu = axisymmetric ? 5 : 10, g.nz = 6;
  g.thickness = 0.012, g.axisymmetric = axisymmetric;
  test::MadeUpFields m;
  m.phi = [](int i, int k) { return 0.3 + 0.02 * i + 0.01 * k; };
  m.vz = [](int i, int k) { return -0.1 * (i + 1) + 0.013 * k; };
  m.contacts = [](int i, int) { return 0.5 * i; };
  m.ff = [](int i, int k) { return (i + k) % 3 / 2.0; };
  m.grains = 30;
  return test::made_up_fields(g, m);
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(FieldsFile, ReadsBackTheGridFieldGridMakes) {
  for (bool axisymmetric : {false, true}) {
    const FieldAccumulator f = some_fields(axisymmetric);
    const std::string path = write(axisymmetric ? "fields_rz.csv" : "fields_xz.csv", fields_csv(f));
    for (FieldKind kind :
         {FieldKind::FreeFall, FieldKind::Contacts, FieldKind::VerticalVelocity, FieldKind::HorizontalVelocity})
      for (double min_samples : {10.0, 1e6}) {
        const Grid2D want = field_grid(f, kind, epsilon_index(f, 0.1), min_samples);
        const Grid2D got = read_field_grid(path, kind, 0.1, min_samples);
        ASSERT_EQ(got.nx, want.nx);
        ASSERT_EQ(got.nz, want.nz);
        EXPECT_NEAR(got.x0, want.x0, 1e-9);
        EXPECT_NEAR(got.z0, want.z0, 1e-9);
        EXPECT_NEAR(got.cell, want.cell, 1e-9);
        EXPECT_EQ(got.valid, want.valid);
        for (std::size_t c = 0; c < want.value.size(); ++c)
          EXPECT_NEAR(got.value[c], want.value[c], 1e-5 * (1 + std::abs(want.value[c]))) << c;  // %.6g
      }
  }
}

TEST(FieldsFile, NamesTheFileLineAndColumnOfWhatIsWrong) {
  const auto says = [](const std::string& text, const std::string& message) {
    const std::string path = write("fields_bad.csv", text);
    try {
      read_field_grid(path, FieldKind::Contacts, 0.1, 1);
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for: " << text;
  };
  says("", "empty");
  says("x_m,z_m,samples\n0,0,1\n", ":1: no column \"contacts_per_grain\"");
  says("x_m,z_m,samples,contacts_per_grain\n0,0,1,2\n0.1,0,1,abc\n", ":3: contacts_per_grain: \"abc\" is not a number");
  says("x_m,z_m,samples,contacts_per_grain\n0,0,1,2\n0.1,0,1,2\n0.35,0,1,2\n", "not evenly spaced");
  says("x_m,z_m,samples,contacts_per_grain\n", "no cells");
  EXPECT_THROW(read_field_grid("/nonexistent/fields.csv", FieldKind::FreeFall, 0.1, 1), std::runtime_error);
}

}  // namespace
}  // namespace sg
