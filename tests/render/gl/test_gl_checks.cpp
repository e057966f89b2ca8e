// Checks of rendered pixels that survive driver changes: the background, the colour bar against the
// colour map, a free-falling grain in the highlight colour, the arch contour where it was put.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/gl/gl_test_scenes.h"

namespace sg::test {
namespace {

int channel_distance(const std::uint8_t* p, const render::Rgba8& c) {
  return std::max({std::abs(p[0] - c.r), std::abs(p[1] - c.g), std::abs(p[2] - c.b)});
}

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
  TestFrame f = hopper_test_frame();
  f.info.arch.reset();
  f.info.heat_map.reset();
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
