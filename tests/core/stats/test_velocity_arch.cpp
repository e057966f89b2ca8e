// The velocity-field arch on synthetic fields with known answers (core/stats/arch.h): the mean flow's
// downward acceleration A = −(v_x ∂v_z/∂x + v_z ∂v_z/∂z)/|g| and its iso-line A = 0.5 over the outlet.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/stats/arch.h"

namespace sg {
namespace {

constexpr double kG = 9.81;        // m/s²
constexpr double kArchCell = 0.002;    // m
constexpr double kHalf = 0.012;    // outlet half-width, m

using ScalarField = std::function<double(double x, double z)>;

// A hopper-like grid: x ∈ [−0.04, 0.04], z ∈ [−0.01, 0.05], sampled at the cell centres.
Grid2D sample_field(const ScalarField& f) {
  Grid2D g{-0.04, -0.01, kArchCell, 40, 30, {}, {}};
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) g.value.push_back(f(g.x_centre(i), g.z_centre(k)));
  return g;
}

TEST(VelocityArch, LinearFieldsGiveTheExactConvectiveAcceleration) {
  // v_x = U, v_z = −c x − s z: A = −(U (−c) + v_z (−s))/g = (U c + s v_z)/g, exact for central and
  // one-sided differences alike, so it must hold in every cell including the edges.
  const double U = 0.3, c = 4.0, s = 7.0;
  const Grid2D vx = sample_field([&](double, double) { return U; });
  const Grid2D vz = sample_field([&](double x, double z) { return -c * x - s * z; });
  const Grid2D a = mean_flow_acceleration(vx, vz, kG);
  for (int k = 0; k < a.nz; ++k)
    for (int i = 0; i < a.nx; ++i) {
      ASSERT_TRUE(a.is_valid(i, k));
      const double v = -c * a.x_centre(i) - s * a.z_centre(k);
      ASSERT_NEAR(a.at(i, k), (U * c + s * v) / kG, 1e-9) << "cell " << i << ", " << k;
    }
}

TEST(VelocityArch, FreeFallBelowASemicircleGivesAnArchAtItsHeight) {
  // Grains at rest above the arch z = √(R² − x²) (R = D0/2 … 1.5 D0/2) and in free fall below it,
  // v_z = −√(2 g (H(x) − z)): A = 1 below the arch and 0 above. The A = 0.5 iso-line must span the
  // outlet and cross the centre within a cell of R.
  for (double R : {kHalf, 1.5 * kHalf}) {
    const auto arch_top = [&](double x) { return std::sqrt(std::max(0.0, R * R - x * x)); };
    const Grid2D vx = sample_field([](double, double) { return 0.0; });
    const Grid2D vz = sample_field([&](double x, double z) {
      const double head = std::abs(x) < R ? arch_top(x) - z : (std::abs(x) < kHalf ? -z : 0.0);
      return head > 0 ? -std::sqrt(2 * kG * head) : 0.0;
    });
    const Grid2D a = mean_flow_acceleration(vx, vz, kG);
    // Inside the free fall, A = 1 away from the boundary (differences there see only free fall), up to
    // the central difference of a square root.
    const int centre = 20, low = 8;  // x = +1 mm, z = 7 mm
    EXPECT_NEAR(a.at(centre, low), 1.0, 0.05);  // v ∂v/∂z of a square root: 2 % discretisation error
    const auto arch = arch_spanning_outlet(iso_lines(a, 0.5), kHalf, 0.0, kArchCell);
    ASSERT_TRUE(arch) << "R = " << R;
    EXPECT_NEAR(height_at_centre(*arch), R, kArchCell) << "R = " << R;
  }
}

TEST(VelocityArch, MaskedCellsAndMismatchedGrids) {
  Grid2D vx = sample_field([](double, double) { return 0.0; });
  Grid2D vz = sample_field([](double, double z) { return -z; });
  vz.valid.assign(vz.value.size(), 1);
  // An isolated valid cell (every neighbour masked) has no derivative: it is invalid.
  vz.valid.assign(vz.value.size(), 0);
  vz.valid[5 * vz.nx + 5] = 1;
  EXPECT_FALSE(mean_flow_acceleration(vx, vz, kG).is_valid(5, 5));
  // A cell whose v_x is masked is invalid even if v_z is fine.
  vz.valid.assign(vz.value.size(), 1);
  vx.valid.assign(vx.value.size(), 1);
  vx.valid[7 * vx.nx + 3] = 0;
  const Grid2D a = mean_flow_acceleration(vx, vz, kG);
  EXPECT_FALSE(a.is_valid(3, 7));
  EXPECT_TRUE(a.is_valid(4, 7));
  vx.nx -= 1;
  vx.value.resize(static_cast<std::size_t>(vx.nx) * vx.nz);
  EXPECT_THROW(mean_flow_acceleration(vx, vz, kG), std::invalid_argument);
}

}  // namespace
}  // namespace sg
