// The grains of an orthographic view are point sprites (GlRenderer::point_sprite_px): they must draw the
// pixels the instanced quads draw, a grain cut by the frame's edge must keep its part inside (a point
// is clipped by its centre: the guard band), and a grain too large for a point falls back to quads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_inverse.hpp>

#include "render/gl/gl_test_scenes.h"
#include "support/image_compare.h"

namespace sg::test {
namespace {

TEST(GlPointSprites, PointsDrawThePixelsOfTheQuads) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = hopper_test_frame();
  const render::RenderScene points = render::build_render_scene(f.geometry, f.options, f.info, 0);
  ASSERT_GT(renderer->point_sprite_px(points, points.camera), 0.0f) << "the hopper's front view draws points";
  const render::RgbaImage with_points = render_frame(*renderer, f);
  f.geometry.largest_radius = 0;  // unknown: quads
  const render::RenderScene quads = render::build_render_scene(f.geometry, f.options, f.info, 0);
  ASSERT_EQ(renderer->point_sprite_px(quads, quads.camera), 0.0f);
  const render::RgbaImage with_quads = render_frame(*renderer, f);
  const ImageDifference d = compare_images(with_quads, with_points, ImageTolerance{});
  std::printf("points against quads: %s\n", d.describe().c_str());
  EXPECT_TRUE(d.within(ImageTolerance{})) << d.describe();
  EXPECT_LE(d.bad_fraction, 0.001) << d.describe();
}

// In perspective (the silo's orbit view) each sprite is sized at its grain's depth.
TEST(GlPointSprites, PerspectivePointsDrawThePixelsOfTheQuads) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = silo_test_frame();
  f.geometry.largest_radius = 0.0018;  // the synthetic grains' radius (the test silo's scene has no size)
  const render::RenderScene points = render::build_render_scene(f.geometry, f.options, f.info, 0);
  ASSERT_FALSE(points.camera.orthographic);
  ASSERT_GT(renderer->point_sprite_px(points, points.camera), 0.0f);
  const render::RgbaImage with_points = render_frame(*renderer, f);
  f.geometry.largest_radius = 0;
  const render::RgbaImage with_quads = render_frame(*renderer, f);
  const ImageDifference d = compare_images(with_quads, with_points, ImageTolerance{});
  std::printf("perspective points against quads: %s\n", d.describe().c_str());
  EXPECT_LE(d.bad_fraction, 0.001) << d.describe();
}

TEST(GlPointSprites, AGrainCutByTheFrameEdgeKeepsItsPartInside) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = without_overlays(hopper_test_frame());
  f.options.speed_range = render::ColourRange{0, 2};
  render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  // A grain whose centre lies 40 % of its radius beyond the left edge of the frame.
  const double r = 0.006, px_per_m = scene.camera.projection[0][0] * 0.5 * f.options.width;
  const glm::dvec3 origin_px = scene.camera.to_pixel({0.0, 0.006, 0.06});
  const double x = (-0.4 * r * px_per_m - origin_px.x) / px_per_m;
  f.geometry.largest_radius = r;
  f.grains = {{float(x), 0.006f, 0.06f, float(r), 0, 0, -1.0f, 1.0f}};
  scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  ASSERT_GT(renderer->point_sprite_px(scene, scene.camera), 0.0f);
  const glm::dvec3 c = scene.camera.to_pixel({x, 0.006, 0.06});
  ASSERT_LT(c.x, 0.0) << "the centre is outside the frame";
  const render::RgbaImage img = render_frame(*renderer, f);
  const render::Rgba8 bg = render::to_rgba8(render::RenderScene{}.background);
  const int inside = int(c.x + 0.3 * r * px_per_m);  // 0.7 r from the centre: on the grain, in the frame
  ASSERT_GE(inside, 0);
  EXPECT_GT(channel_distance(img.at(inside, int(c.y)), bg), 40) << "pixel " << inside << " of the cut grain";
}

TEST(GlPointSprites, AGrainTooLargeForAPointIsAQuad) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = without_overlays(hopper_test_frame());
  // Zoomed in 2,000 times: a grain of the scene's largest radius is thousands of pixels across, more
  // than any GL's largest point.
  f.options.zoom = 2000;
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  EXPECT_EQ(renderer->point_sprite_px(scene, scene.camera), 0.0f);
  // One such grain where the frame's centre looks, drawn as a quad: the frame's centre is on it.
  const glm::dvec4 at = glm::inverse(scene.camera.projection * scene.camera.view) * glm::dvec4(0, 0, 0, 1);
  const float r = float(f.geometry.largest_radius);
  f.grains = {{float(at.x / at.w), float(at.y / at.w), float(at.z / at.w), r, 0, 0, -1.0f, 1.0f}};
  const render::RgbaImage img = render_frame(*renderer, f);
  const render::Rgba8 bg = render::to_rgba8(render::RenderScene{}.background);
  EXPECT_GT(channel_distance(img.at(f.options.width / 2, f.options.height / 2), bg), 40);
}

}  // namespace
}  // namespace sg::test
