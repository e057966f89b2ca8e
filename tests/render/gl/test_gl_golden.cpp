// Image regression tests: small seeded scenes rendered headless (Mesa llvmpipe in CI) against golden PNGs
// in tests/render/golden/ with a tolerance. Re-bless after an intended change with
//   SANDGLASS_BLESS=1 build/release/bin/sandglass_tests --gtest_filter='GlGolden*'
#include <gtest/gtest.h>

#include "render/gl/gl_test_scenes.h"
#include "support/image_compare.h"

namespace sg::test {
namespace {

std::string failure_dir() { return ::testing::TempDir() + "sandglass_render_failures"; }

TEST(GlGolden, HopperFrontView) {
  SG_REQUIRE_RENDERER(renderer);
  const render::RgbaImage img = render_frame(*renderer, hopper_test_frame());
  const std::string problem = check_against_golden("hopper_front", img, ImageTolerance{}, failure_dir());
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST(GlGolden, SiloOrbitView) {
  SG_REQUIRE_RENDERER(renderer);
  const render::RgbaImage img = render_frame(*renderer, silo_test_frame());
  const std::string problem = check_against_golden("silo_orbit", img, ImageTolerance{}, failure_dir());
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST(GlGolden, HopperWithTheOutletInset) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = hopper_test_frame();
  f.options.width = 480, f.options.height = 240, f.options.inset = true;
  f.info.heat_map.reset();
  // Three arches of made-up heights over the outlet, as the statistics give them.
  const double d0 = f.geometry.outlet_width;
  for (const auto& [name, h] : {std::pair{"free-fall", 0.55}, {"contact-number", 0.5}, {"velocity", 0.45}}) {
    Polyline arch;
    for (int k = 0; k <= 8; ++k) {
      const double a = 3.14159265358979 * k / 8;
      arch.points.push_back({0.5 * d0 * std::cos(a), h * d0 * std::sin(a)});
    }
    f.info.arches.push_back({name, arch});
  }
  const render::RgbaImage img = render_frame(*renderer, f);
  const std::string problem = check_against_golden("hopper_inset", img, ImageTolerance{}, failure_dir());
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST(GlGolden, NoMultisamplingAndOtherSizesRender) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = hopper_test_frame();
  f.options.samples = 1;
  f.options.width = 161, f.options.height = 97;  // odd sizes: rows are not padded
  const render::RgbaImage img = render_frame(*renderer, f);
  ASSERT_EQ(img.width, 161);
  ASSERT_EQ(img.height, 97);
  ASSERT_EQ(img.pixels.size(), 161u * 97u * 4u);
  // A resize back to the golden's size gives the golden again.
  const render::RgbaImage again = render_frame(*renderer, hopper_test_frame());
  const std::string problem = check_against_golden("hopper_front", again, ImageTolerance{}, failure_dir());
  EXPECT_TRUE(problem.empty()) << problem;
}

TEST(ImageCompare, FindsAChangedRegionAndWritesTheDiff) {
  render::RgbaImage a;
  a.width = 20, a.height = 10;
  a.pixels.assign(20 * 10 * 4, 100);
  render::RgbaImage b = a;
  for (int y = 0; y < 10; ++y) b.at(3, y)[0] = 200;  // a column of 10 pixels, 5 %
  const ImageDifference d = compare_images(a, b, ImageTolerance{});
  EXPECT_EQ(d.bad_pixels, 10);
  EXPECT_EQ(d.max_abs, 100);
  EXPECT_FALSE(d.within(ImageTolerance{}));
  EXPECT_TRUE(compare_images(a, a, ImageTolerance{}).within(ImageTolerance{}));
  const render::RgbaImage diff = difference_image(a, b);
  EXPECT_GT(diff.at(3, 5)[0], 200);
  EXPECT_EQ(diff.at(3, 5)[1], 0);
  EXPECT_EQ(diff.at(4, 5)[0], diff.at(4, 5)[1]);  // unchanged: grey
}

}  // namespace
}  // namespace sg::test
