// The seed-to-seed band of an arch's contour, on made-up arches with known heights.
#include <gtest/gtest.h>

#include <cmath>

#include "core/stats/arch.h"

namespace sg {
namespace {

TEST(ArchBand, MeanAndScatterOfTheHeightsAtEachX) {
  // Semicircles of radius 1 and 1.2 (m): at x = 0 the heights are 1 and 1.2; at x = 0.6 √(1 − 0.36) and
  // √(1.44 − 0.36); at x = 1.1 only the larger one is there.
  const std::vector<Polyline> arches = {ideal_arch(1.0, 2001), ideal_arch(1.2, 2001)};
  const std::vector<ArchBandPoint> band = arch_band(arches, {0.0, 0.6, 1.1, 2.0});
  ASSERT_EQ(band.size(), 4u);
  EXPECT_EQ(band[0].n, 2);
  EXPECT_NEAR(band[0].mean_z, 1.1, 1e-6);
  EXPECT_NEAR(band[0].std_z, 0.2 / std::sqrt(2.0), 1e-6);
  const double a = std::sqrt(1 - 0.36), b = std::sqrt(1.44 - 0.36);
  EXPECT_NEAR(band[1].mean_z, 0.5 * (a + b), 1e-5);
  EXPECT_NEAR(band[1].std_z, std::abs(b - a) / std::sqrt(2.0), 1e-5);
  EXPECT_EQ(band[2].n, 1);
  EXPECT_NEAR(band[2].mean_z, std::sqrt(1.44 - 1.21), 1e-4);
  EXPECT_TRUE(std::isnan(band[2].std_z)) << "one arch has no scatter";
  EXPECT_EQ(band[3].n, 0);
  EXPECT_TRUE(std::isnan(band[3].mean_z));
  EXPECT_DOUBLE_EQ(band[1].x, 0.6);
}

}  // namespace
}  // namespace sg
