#include "render/gl/gl_test_scenes.h"

#include "core/scene/embedded_scene.h"
#include "core/scene/hopper_builder.h"
#include "core/scene/scene_loader.h"
#include "core/stats/contour.h"
#include "render/synthetic_grains.h"

namespace sg::test {

render::GlRenderer* shared_renderer(std::string* why) {
  static std::unique_ptr<render::GlContext> context;
  static std::unique_ptr<render::GlRenderer> renderer;
  static std::string failure;
  if (!renderer && failure.empty()) {
    try {
      context = render::create_gl_context({});
      renderer = std::make_unique<render::GlRenderer>(*context);
      std::printf("renderer tests on %s\n", context->description().c_str());
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (!renderer && why) *why = "no OpenGL context: " + failure;
  return renderer.get();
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

render::RgbaImage render_frame(render::GlRenderer& r, const TestFrame& f) {
  const render::RenderScene scene = render::build_render_scene(
      f.geometry, f.options, f.info, render::max_speed(f.grains.data(), f.grains.size()));
  r.upload_instances(f.grains.data(), f.grains.size());
  r.draw(scene, f.grains.size());
  return r.read_pixels();
}

}  // namespace sg::test
