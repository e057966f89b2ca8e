// Shared set-up of the renderer's GL tests: one context per test binary (skipped with the reason when no
// platform works) and small seeded scenes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/gl/gl_context.h"
#include "render/gl/gl_renderer.h"
#include "render/scene_builder.h"

namespace sg::test {

// The process's context and renderer, made on first use; null with `why` set when no platform works.
render::GlRenderer* shared_renderer(std::string* why);

struct TestFrame {
  render::SceneGeometry geometry;
  std::vector<GrainInstance> grains;
  render::FrameInfo info;
  render::ViewOptions options;
};

// The default hopper's geometry with 600 synthetic grains, an arch and a heat map, at 320 × 240.
TestFrame hopper_test_frame();
// A small silo (orbit camera) with 1500 synthetic grains, at 320 × 240.
TestFrame silo_test_frame();

render::RgbaImage render_frame(render::GlRenderer& r, const TestFrame& f);

// `f` without its arch and heat map: for grains placed by hand.
TestFrame without_overlays(TestFrame f);

// The largest difference of the red, green and blue channels of pixel `p` from `c` (0…255).
int channel_distance(const std::uint8_t* p, const render::Rgba8& c);

}  // namespace sg::test

#define SG_REQUIRE_RENDERER(var)                         \
  std::string why_no_gl;                                 \
  render::GlRenderer* var = shared_renderer(&why_no_gl); \
  if (!var) GTEST_SKIP() << why_no_gl
