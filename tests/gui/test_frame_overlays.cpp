// What a frame shows of the fields: the heat map only over the bed and what flows out of it, not over
// the recycled grains' rain above it (gui/frame_overlays.h).
#include <gtest/gtest.h>

#include "gui/frame_overlays.h"

namespace sg::gui {
namespace {

TEST(FrameOverlays, TheHeatMapCoversTheBedAndTheJetButNotTheRainAbove) {
  // Contacts per grain, 3 columns × 6 rows from the bottom: the jet below the outlet (row 0, no
  // contacts), the bed (rows 1–2; lower in the middle column, where it drains), rain (rows 3–5).
  Grid2D c;
  c.x0 = -0.015, c.z0 = -0.01, c.cell = 0.01, c.nx = 3, c.nz = 6;
  c.value = {0.0, 0.1, 0.0,   // jet
             3.5, 2.0, 3.4,   // bed
             3.0, 0.4, 2.9,   // bed at the sides, the outlet's funnel in the middle
             0.2, 0.0, 0.1,   // rain
             0.0, 0.0, 0.0,   //
             0.0, 4.0, 0.0};  // a sparse cell (too few samples) is no evidence of a bed
  c.valid.assign(18, 1);
  c.valid[5 * 3 + 1] = 0;
  const std::vector<std::uint8_t> shown = bed_cells(c);
  ASSERT_EQ(shown.size(), 18u);
  const auto at = [&](int i, int k) { return int(shown[std::size_t(k) * 3 + i]); };
  for (int k = 0; k < 3; ++k) EXPECT_EQ(at(0, k), 1) << k;  // the jet and the bed
  EXPECT_EQ(at(0, 3), 1);                                   // one cell above the bed: its surface
  EXPECT_EQ(at(0, 4), 0);                                   // the rain
  EXPECT_EQ(at(1, 2), 1);                                   // above the middle's top dense cell
  EXPECT_EQ(at(1, 3), 0);
  EXPECT_EQ(at(1, 5), 0);
  // A column without a bed shows nothing.
  Grid2D rain = c;
  rain.value.assign(18, 0.0);
  for (std::uint8_t s : bed_cells(rain)) EXPECT_EQ(s, 0);
}

}  // namespace
}  // namespace sg::gui
