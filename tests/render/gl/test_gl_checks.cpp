// Checks of rendered pixels that survive driver changes: the background, the colour bar against the
// colour map, a free-falling grain in the highlight colour, the arch contour where it was put.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/gtc/matrix_inverse.hpp>

#include "render/gl/gl_test_scenes.h"

namespace sg::test {
namespace {

TEST(GlChecks, BackgroundWhereNothingIsDrawn) {
  SG_REQUIRE_RENDERER(renderer);
  const TestFrame f = hopper_test_frame();
  const render::RgbaImage img = render_frame(*renderer, f);
  const render::Rgba8 bg = render::to_rgba8(render::RenderScene{}.background);
  // The bottom-right corner of the colour-bar strip is empty.
  EXPECT_LE(channel_distance(img.at(img.width - 2, img.height - 2), bg), 1);
  EXPECT_EQ(img.at(img.width - 2, img.height - 2)[3], 255);
}

TEST(GlChecks, ColourBarPixelsFollowTheColourMap) {
  SG_REQUIRE_RENDERER(renderer);
  for (render::ColourMap map : {render::ColourMap::Viridis, render::ColourMap::Turbo}) {
    TestFrame f = hopper_test_frame();
    f.options.colour_map = map;
    const render::RgbaImage img = render_frame(*renderer, f);
    const render::PixelRect bar = render::colour_bar_rect(f.options);
    const int x = int(bar.x + 0.5 * bar.width);
    for (double t : {0.05, 0.25, 0.5, 0.75, 0.95}) {
      const int y = int(bar.y + bar.height * (1 - t));
      const double t_pixel = 1 - (y + 0.5 - bar.y) / bar.height;  // t at the pixel centre
      const render::Rgba8 want = render::to_rgba8(render::sample_colour_map(map, t_pixel));
      EXPECT_LE(channel_distance(img.at(x, y), want), 6) << render::colour_map_name(map) << " at t = " << t;
    }
  }
}

// The test hopper without its arch and heat map, speeds coloured over 0 … 2 m/s: for grains placed by hand.
TestFrame grains_only_frame() {
  TestFrame f = without_overlays(hopper_test_frame());
  f.options.speed_range = render::ColourRange{0, 2};
  return f;
}

TEST(GlChecks, FreeFallingGrainKeepsItsSpeedColourInsideAHighlightRim) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = grains_only_frame();
  // One big free-falling grain in the middle of the hopper and one in contact beside it.
  const float r = 0.006f;
  f.grains = {{-0.03f, 0.006f, 0.06f, r, 0, 0, -1.0f, 0.0f}, {0.03f, 0.006f, 0.06f, r, 0, 0, -1.0f, 0.5f}};
  const render::RgbaImage img = render_frame(*renderer, f);
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  const render::GrainStyle& s = scene.grains;
  // At the centre of the disc the normal faces the headlight: colour × (ambient + diffuse) + specular.
  const auto lit = [&s](const render::Rgb& c) {
    const float k = s.ambient + s.diffuse;
    return render::to_rgba8({c.r * k + s.specular, c.g * k + s.specular, c.b * k + s.specular});
  };
  const glm::dvec3 free_px = scene.camera.to_pixel({-0.03, 0.006, 0.06});
  const glm::dvec3 contact_px = scene.camera.to_pixel({0.03, 0.006, 0.06});
  const render::Rgb speed_colour = render::sample_colour_map(s.colour_map, 0.5);
  // The free-falling grain keeps its speed colour at the centre, inside a rim of the highlight colour.
  EXPECT_LE(channel_distance(img.at(int(free_px.x), int(free_px.y)), lit(speed_colour)), 8);
  const glm::dvec3 rim_px = scene.camera.to_pixel({-0.03 + 0.85 * r, 0.006, 0.06});
  const std::uint8_t* rim = img.at(int(rim_px.x), int(rim_px.y));
  const render::Rgba8 highlight = render::to_rgba8(s.highlight);
  EXPECT_LE(channel_distance(rim, highlight), 60) << int(rim[0]) << " " << int(rim[1]) << " " << int(rim[2]);
  EXPECT_LE(channel_distance(img.at(int(contact_px.x), int(contact_px.y)), lit(speed_colour)), 8);
  const glm::dvec3 contact_rim = scene.camera.to_pixel({0.03 + 0.85 * r, 0.006, 0.06});
  EXPECT_GT(channel_distance(img.at(int(contact_rim.x), int(contact_rim.y)), highlight), 100);
}

TEST(GlChecks, DischargedAndRecycledGrainsAreDimmedOnRequest) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = grains_only_frame();
  const float r = 0.004f;
  // One grain below the outlet's plane (z = 0), one in the hopper, both at mid-range speed, no free fall.
  // And a recycled one raining onto the fill: free-falling (deviation 0) far above the outlet.
  f.grains = {{0.0f, 0.006f, -0.006f, r, 0, 0, -1.0f, 1.0f},
              {0.04f, 0.006f, 0.06f, r, 0, 0, -1.0f, 1.0f},
              {-0.04f, 0.006f, 0.1f, r, 0, 0, -1.0f, 0.0f}};
  f.options.dim_recycled = true;
  const render::RgbaImage img = render_frame(*renderer, f);
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  EXPECT_EQ(scene.grains.dim_below_z, 0.0f);
  EXPECT_NEAR(scene.grains.dim_free_above_z, 2 * f.geometry.outlet_width, 1e-7);
  const render::GrainStyle& s = scene.grains;
  const render::Rgb c = render::sample_colour_map(s.colour_map, 0.5);
  const float k = s.ambient + s.diffuse;
  const auto lit = [&](float dim) {
    return render::to_rgba8({c.r * dim * k + s.specular, c.g * dim * k + s.specular, c.b * dim * k + s.specular});
  };
  const glm::dvec3 low = scene.camera.to_pixel({0.0, 0.006, -0.006}), high = scene.camera.to_pixel({0.04, 0.006, 0.06});
  EXPECT_LE(channel_distance(img.at(int(low.x), int(low.y)), lit(0.3f)), 8);
  EXPECT_LE(channel_distance(img.at(int(high.x), int(high.y)), lit(1.0f)), 8);
  const glm::dvec3 rain = scene.camera.to_pixel({-0.04, 0.006, 0.1});
  EXPECT_LE(channel_distance(img.at(int(rain.x), int(rain.y)), lit(0.3f)), 8);
}

TEST(GlChecks, ArchContourLiesWhereItWasPut) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = hopper_test_frame();
  f.grains.clear();
  f.info.heat_map.reset();
  f.options.contour_width_px = 4;
  // A flat "arch" at z = 0.05 m from x = −0.05 to 0.05 m.
  Polyline line;
  line.points = {{-0.05, 0.05}, {0.0, 0.05}, {0.05, 0.05}};
  f.info.arch = line;
  const render::RgbaImage img = render_frame(*renderer, f);
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  const glm::dvec3 on = scene.camera.to_pixel({0.0, 0.006, 0.05});
  const render::Rgba8 white{255, 255, 255, 255};
  EXPECT_LE(channel_distance(img.at(int(on.x), int(on.y)), white), 3);
  EXPECT_GT(channel_distance(img.at(int(on.x), int(on.y) + 6), white), 100);  // 6 px below: not the line
  EXPECT_GT(channel_distance(img.at(int(on.x), int(on.y) - 6), white), 100);
  const glm::dvec3 beyond = scene.camera.to_pixel({0.065, 0.006, 0.05});  // past its end
  EXPECT_GT(channel_distance(img.at(int(beyond.x), int(beyond.y)), white), 100);
}

// The grain billboards lie in each sphere's front plane and declare depth_greater (the GPU's early depth
// test then rejects hidden grains): a grain behind another stays hidden whichever is drawn first.
TEST(GlChecks, AGrainBehindAnotherStaysHiddenInEitherDrawOrder) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = grains_only_frame();
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  const float r = 0.005f;
  const GrainInstance a{0.0f, 0.002f, 0.06f, r, 0, 0, -0.2f, 1.0f}, b{0.0f, 0.010f, 0.06f, r, 0, 0, -1.8f, 1.0f};
  const glm::dvec3 pa = scene.camera.to_pixel({0.0, 0.002, 0.06}), pb = scene.camera.to_pixel({0.0, 0.010, 0.06});
  const bool a_in_front = pa.z < pb.z;
  const render::Rgb front = render::sample_colour_map(scene.grains.colour_map, a_in_front ? 0.1 : 0.9);
  const float k = scene.grains.ambient + scene.grains.diffuse, sp = scene.grains.specular;
  const render::Rgba8 want = render::to_rgba8({front.r * k + sp, front.g * k + sp, front.b * k + sp});
  for (bool a_first : {true, false}) {
    f.grains = a_first ? std::vector<GrainInstance>{a, b} : std::vector<GrainInstance>{b, a};
    const render::RgbaImage img = render_frame(*renderer, f);
    EXPECT_LE(channel_distance(img.at(int(pa.x), int(pa.y)), want), 8) << (a_first ? "a drawn first" : "b drawn first");
  }
}

// In perspective the billboard (in the sphere's front plane) covers the whole silhouette of a grain far
// off the view axis: at a 90° field of view, near a corner, the silhouette's outermost point (where the
// ray from the eye grazes the sphere) is drawn and the pixels just beyond it are background.
TEST(GlChecks, AGrainFarOffAxisInPerspectiveHasItsWholeSilhouette) {
  SG_REQUIRE_RENDERER(renderer);
  TestFrame f = without_overlays(silo_test_frame());
  f.options.fov_deg = 90;
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info, 0);
  const glm::dmat4 to_world = glm::inverse(scene.camera.view);
  // A grain at 35° off the axis towards the top right corner, 30 % of the way to the far end of the box.
  const glm::dvec3 box_centre = glm::dvec3(scene.camera.view * glm::dvec4(f.geometry.bounds.centre(), 1.0));
  const double depth = -box_centre.z, t = std::tan(35.0 * M_PI / 180) / std::sqrt(2.0);
  const glm::dvec3 c{t * depth, t * depth, -depth};
  const double radius = 0.15 * depth;
  f.grains = {{0, 0, 0, float(radius), 0, 0, -1.0f, 1.0f}};
  const glm::dvec3 c_world = glm::dvec3(to_world * glm::dvec4(c, 1.0));
  f.grains[0].x = float(c_world.x), f.grains[0].y = float(c_world.y), f.grains[0].z = float(c_world.z);
  const render::RgbaImage img = render_frame(*renderer, f);
  // The grazing rays furthest from and nearest to the axis: ĉ turned away from it, or towards it, by
  // asin(r / |c|). The front plane's billboard must reach furthest on the side towards the axis.
  const glm::dvec3 c_hat = glm::normalize(c), c_xy{c.x, c.y, 0};
  const glm::dvec3 away = glm::normalize(c_xy - glm::dot(c_xy, c_hat) * c_hat);
  const double alpha = std::asin(radius / glm::length(c));
  const glm::dvec3 centre = scene.camera.to_pixel(c_world);
  const render::Rgba8 bg = render::to_rgba8(render::RenderScene{}.background);
  for (double side : {1.0, -1.0}) {
    const glm::dvec3 graze = (std::cos(alpha) * c_hat + side * std::sin(alpha) * away) *
                             (glm::length(c) * std::cos(alpha));
    const glm::dvec3 edge = scene.camera.to_pixel(glm::dvec3(to_world * glm::dvec4(graze, 1.0)));
    const glm::dvec2 out = glm::normalize(glm::dvec2(edge) - glm::dvec2(centre));
    std::printf("silhouette edge %s the axis at (%.1f, %.1f) px, %.1f px from the centre's image\n",
                side > 0 ? "away from" : "towards", edge.x, edge.y, glm::length(glm::dvec2(edge) - glm::dvec2(centre)));
    const glm::dvec2 inside = glm::dvec2(edge) - 2.5 * out, beyond = glm::dvec2(edge) + 2.5 * out;
    EXPECT_GT(channel_distance(img.at(int(inside.x), int(inside.y)), bg), 20) << "2.5 px inside, side " << side;
    EXPECT_LE(channel_distance(img.at(int(beyond.x), int(beyond.y)), bg), 1) << "2.5 px beyond, side " << side;
  }
}

TEST(GlContextSelection, UnknownPlatformNameIsRefusedWithTheAllowedOnes) {
  try {
    render::parse_gl_platform("vulkan", "--gl");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--gl = \"vulkan\""), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("egl-surfaceless"), std::string::npos);
  }
}

TEST(GlContextSelection, EglDeviceWithoutThatCudaDeviceSaysWhy) {
  // No machine has CUDA device 999: the failure lists the platform and the devices it saw.
  render::GlContextRequest r;
  r.platform = render::GlPlatform::EglDevice;
  r.cuda_device = 999;
  try {
    render::create_gl_context(r);
    FAIL() << "made a context";
  } catch (const render::GlContextError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("egl-device: "), std::string::npos) << m;
    EXPECT_EQ(m.find("egl-surfaceless"), std::string::npos) << "an explicit platform is the only one tried: " << m;
  }
}

}  // namespace
}  // namespace sg::test
