#include "render/gl/gl_test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
#include "core/scene/scene_loader.h"
#include "core/stats/contour.h"
#include "render/synthetic_grains.h"

namespace sg::test {

namespace {

// One context and renderer for the whole test binary (creating an EGL context per test costs ~0.3 s).
struct SharedGl {
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<render::GlRenderer> renderer;
  std::string failure;
};
SharedGl& shared_gl() {
  static SharedGl gl;
  return gl;
}

// Releases them when the tests end, before exit: left to static destruction, the renderer's GL calls and
// eglTerminate would run after the NVIDIA EGL driver's own exit handlers, and the binary crashed at exit
// (SIGSEGV after the last test, seen on an H100 only; Mesa does not mind).
class ReleaseSharedGl : public ::testing::Environment {
 public:
  void TearDown() override {
    shared_gl().renderer.reset();
    shared_gl().context.reset();
  }
};
[[maybe_unused]] ::testing::Environment* const kReleaseSharedGl =
    ::testing::AddGlobalTestEnvironment(new ReleaseSharedGl);

}  // namespace

render::GlRenderer* shared_renderer(std::string* why) {
  SharedGl& gl = shared_gl();
  if (!gl.renderer && gl.failure.empty()) {
    try {
      gl.context = render::create_gl_context({});
      gl.renderer = std::make_unique<render::GlRenderer>(*gl.context);
      std::printf("renderer tests on %s\n", gl.context->description().c_str());
    } catch (const std::exception& e) {
      gl.failure = e.what();
    }
  }
  if (!gl.renderer && why) *why = "no OpenGL context: " + gl.failure;
  return gl.renderer.get();
}

TestFrame hopper_test_frame() {
  TestFrame f;
  const Scene scene = load_scene_string(embedded_default_scene(), "<embedded>").scene;
  f.geometry = render::scene_geometry(scene);
  // Frame only the lower part of the tall hopper, where the synthetic grains are.
  f.geometry.bounds.hi.z = 0.12;
  render::SyntheticGrainOptions g;
  g.count = 600, g.seed = 7, g.radius = 0.002, g.outlet_half_width = 0.012;
  f.grains = render::synthetic_grains(f.geometry.bounds, g);
  f.info.time = 1.25;
  f.info.grains_in_hopper = 582;
  f.info.flow_rate = 0.1003;
  f.info.arch = ideal_arch(0.012, 24);
  Grid2D field;
  field.x0 = -0.02, field.z0 = 0, field.cell = 0.004, field.nx = 10, field.nz = 5;
  for (int k = 0; k < field.nz; ++k)
    for (int i = 0; i < field.nx; ++i) field.value.push_back(1.0 - 0.2 * k - 0.02 * std::abs(i - 4.5));
  f.info.heat_map = field;
  f.info.heat_map_title = "free-fall fraction";
  f.options.width = 320, f.options.height = 240;
  return f;
}

TestFrame silo_test_frame() {
  TestFrame f;
  HopperSpec h;
  h.shape = HopperSpec::Shape::Cylinder;
  h.width = 0.06, h.height = 0.1, h.outlet_width = 0.012;
  Scene scene;
  scene.name = "test_silo";
  scene.hopper = h;
  build_silo_walls(h, scene.walls);
  scene.hopper->removal_depth = 0.015;
  f.geometry = render::scene_geometry(scene);
  render::SyntheticGrainOptions g;
  g.count = 1500, g.seed = 11, g.cylinder = true, g.radius = 0.0018, g.outlet_half_width = 0.006;
  f.grains = render::synthetic_grains(f.geometry.bounds, g);
  f.info.time = 0.5;
  f.options.width = 320, f.options.height = 240;
  f.options.speed_range = render::ColourRange{0, 2};
  f.options.colour_map = render::ColourMap::Turbo;
  return f;
}

TestFrame without_overlays(TestFrame f) {
  f.info.arch.reset();
  f.info.heat_map.reset();
  return f;
}

int channel_distance(const std::uint8_t* p, const render::Rgba8& c) {
  return std::max({std::abs(p[0] - c.r), std::abs(p[1] - c.g), std::abs(p[2] - c.b)});
}

render::RgbaImage render_frame(render::GlRenderer& r, const TestFrame& f) {
  const render::RenderScene scene = render::build_render_scene(f.geometry, f.options, f.info,
                                                               render::max_speed(f.grains.data(), f.grains.size()));
  r.upload_instances(f.grains.data(), f.grains.size());
  r.draw(scene, f.grains.size());
  return r.read_pixels();
}

}  // namespace sg::test
