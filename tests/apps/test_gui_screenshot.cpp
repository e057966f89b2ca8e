// `sandglass gui` shows the hopper: a screenshot of a scripted session under Xvfb (as CI runs it) has
// the walls, the closed outlet and the grains where the scene puts them. The small test hopper
// (tests/data/scenes/small_hopper.toml: L = 80 mm, H = 0.2 m, D0 = 24 mm, 500 grains of d = 4 mm on a
// lattice of spacing 1.1 d, 18 × 2 a layer, so 14 layers, 61.6 mm) after 400 steps (6 ms: the grains
// have fallen 0.2 mm). The front view's scale is measured from the walls and the rest checked against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "render/image.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"

namespace sg {
namespace {

constexpr double kWidthM = 0.08, kHeightM = 0.2, kOutletM = 0.024, kFillTopM = 0.0616;
constexpr int kViewLeft = 390;        // px: the panels' column (gui/gui_app.h)
constexpr int kColourBarLeft = 1100;  // px: the colour bar strip of a 1280 px window, and its labels

// The walls (150, 154, 165) shaded: grey, neither dark nor white.
bool wall_grey(const std::uint8_t* p) {
  return p[0] > 110 && p[0] < 215 && std::abs(p[0] - p[1]) < 14 && std::abs(p[1] - p[2]) < 20;
}
// The closed outlet (214, 96, 60) shaded.
bool gate_orange(const std::uint8_t* p) { return p[0] > 150 && p[1] > 50 && p[1] < 0.7 * p[0] && p[2] < 0.6 * p[0]; }
// A grain at rest: the slow end of viridis (68, 1, 84), shaded: a saturated purple.
bool slow_grain(const std::uint8_t* p) { return p[2] > 40 && p[2] > p[1] + 25 && p[0] > p[1] + 15; }

double share(const render::RgbaImage& img, int x0, int x1, int y0, int y1, bool (*is)(const std::uint8_t*)) {
  long n = 0, hit = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) ++n, hit += is(img.at(x, y));
  return n ? static_cast<double>(hit) / n : 0.0;
}

class GuiScreenshot : public test::TempDirTest {};

TEST_F(GuiScreenshot, ShowsTheWallsTheClosedOutletAndTheBedWhereTheSceneHasThem) {
  if (test::run_shell("command -v xvfb-run && command -v Xvfb").code != 0)
    GTEST_SKIP() << "xvfb-run / Xvfb not installed (xvfb, xauth)";
  const std::string shot = path("hopper.png");
  const test::CliResult r =
      test::run_shell("xvfb-run -a -s '-screen 0 1280x800x24' " + test::cli_path() + " gui " + test::source_dir() +
                      "/tests/data/scenes/small_hopper.toml --backend cpu --threads 1 --script 'speed 50; play "
                      "400; set free-fall off; frames 1; screenshot " +
                      shot + "; quit'");
  if (r.code == 4 && r.output.find("OpenGL 4.5") != std::string::npos)
    GTEST_SKIP() << "Xvfb gives no OpenGL 4.5 core context: " << r.output;
  if (r.output.find("this build of sandglass has no GUI") != std::string::npos) GTEST_SKIP() << r.output;
  ASSERT_EQ(r.code, 0) << r.output;
  const render::RgbaImage img = render::read_png(shot);
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 800);

  // The side walls: the two columns of the view most covered in wall grey, each over most of its height.
  std::vector<double> column(img.width, 0.0);
  for (int x = kViewLeft; x < kColourBarLeft; ++x) column[x] = share(img, x, x + 1, 0, img.height, wall_grey);
  const int left = static_cast<int>(std::max_element(column.begin(), column.begin() + img.width / 2 + 100) -
                                    column.begin());
  const int right = static_cast<int>(std::max_element(column.begin() + left + 20, column.end()) - column.begin());
  ASSERT_GT(column[left], 0.5) << "no side wall at the left";
  ASSERT_GT(column[right], 0.5) << "no side wall at the right";
  const double px_per_m = (right - left) / kWidthM;
  ASSERT_GT(px_per_m, 1000) << "the walls are " << right - left << " px apart";

  // The bottom plate: the row between the walls most covered in grey, with the closed outlet (D0 wide,
  // centred) in orange.
  int bottom = 0;
  double best = 0;
  for (int y = 0; y < img.height; ++y)
    if (const double s = share(img, left + 3, right - 2, y, y + 1, wall_grey); s > best) best = s, bottom = y;
  EXPECT_GT(best, 0.5) << "no bottom plate";
  int gate_from = -1, gate_to = -1;  // within the plate's thickness: a few rows from its top row
  for (int x = left; x <= right; ++x)
    for (int y = bottom - 2; y <= bottom + 8; ++y)
      if (gate_orange(img.at(x, y))) gate_to = x, gate_from = gate_from < 0 ? x : gate_from;
  ASSERT_GE(gate_from, 0) << "no closed outlet in the bottom plate (row " << bottom << ")";
  EXPECT_NEAR(gate_to - gate_from, kOutletM * px_per_m, 0.15 * kOutletM * px_per_m);
  EXPECT_NEAR(0.5 * (gate_from + gate_to), 0.5 * (left + right), 4);
  // The walls reach the hopper's height above the bottom, and no higher than the view.
  int top = bottom;
  while (top > 0 && wall_grey(img.at(left, top - 1))) --top;
  EXPECT_NEAR(bottom - top, kHeightM * px_per_m, 0.1 * kHeightM * px_per_m);

  // The bed: slow (purple) grains fill the hopper up to the lattice's top, none above it or outside.
  const auto row_at = [&](double z_m) { return static_cast<int>(bottom - z_m * px_per_m); };
  const int inner0 = left + 4, inner1 = right - 3;
  EXPECT_GT(share(img, inner0, inner1, row_at(kFillTopM - 0.005), row_at(0.003), slow_grain), 0.3)
      << "no bed above the bottom";
  EXPECT_LT(share(img, inner0, inner1, row_at(kHeightM - 0.01), row_at(kFillTopM + 0.01), slow_grain), 0.005)
      << "grains above the bed";
  EXPECT_LT(share(img, kViewLeft, left - 6, row_at(kFillTopM), row_at(0), slow_grain), 0.005)
      << "grains left of the hopper";
  EXPECT_LT(share(img, right + 6, kColourBarLeft, row_at(kFillTopM), row_at(0), slow_grain), 0.005)
      << "grains right of the hopper";
}

}  // namespace
}  // namespace sg
