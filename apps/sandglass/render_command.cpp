#include "apps/sandglass/render_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <stdexcept>

#include "core/io/vtu_writer.h"
#include "core/scene/scene_loader.h"
#include "render/synthetic_grains.h"
#ifdef SANDGLASS_RENDER_CUDA_INTEROP
#include "render/gl/cuda_instance_buffer.h"
#endif

namespace sg::app {

int render_command(const RenderCommandArgs& a) {
  const render::ViewOptions view = view_options(a.view);
  double time = 0;
  const ParticleState state = read_vtu(a.snapshot, &time);
  std::vector<GrainInstance> grains(state.size());
  Scene scene;
  if (!a.scene.empty()) {
    LoadedScene ls = load_scene_file(a.scene);
    for (const auto& w : ls.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    scene = std::move(ls.scene);
  } else {
    scene.name = a.snapshot;
  }
  pack_grain_instances(make_host_view(state), scene.gravity, grains.data());
  const render::SceneGeometry geometry = render::scene_geometry(scene, grains.data(), grains.size());

  RenderSession session = open_render_session(a.view);
  render::FrameInfo info;
  info.time = time;
  session.renderer->upload_instances(grains.data(), grains.size());
  session.renderer->draw(render::build_render_scene(geometry, view, info, render::max_speed(grains.data(), grains.size())),
                         grains.size());
  render::write_png(a.output, session.renderer->read_pixels());
  std::printf("wrote        %s (%dx%d, %zu grains at t = %.4g s, %s)\n", a.output.c_str(), view.width, view.height,
              grains.size(), time, session.context->description().c_str());
  return 0;
}

namespace {

// A wide quasi-2D hopper (thickness 3 d, d = 4 mm) whose packing of `grains` fills about 60 % of a
// 16:9 front view, so the image is covered as in a real run.
render::Bounds3 bench_bounds(long grains) {
  const double spacing = 2.2 * 0.002, layers = 2;
  const double area = double(grains) / layers * spacing * spacing / 0.6;
  const double width = std::sqrt(area * 16.0 / 9.0), height = area / width;
  return {{-0.5 * width, 0, -0.05 * height}, {0.5 * width, 0.012, height}};
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int bench_render_command(const BenchRenderArgs& a) {
  if (a.grains < 1) throw std::invalid_argument("--grains " + std::to_string(a.grains) + ": must be ≥ 1");
  if (a.frames < 1) throw std::invalid_argument("--frames " + std::to_string(a.frames) + ": must be ≥ 1");
  const render::ViewOptions view = view_options(a.view);
  Scene scene;
  scene.name = "bench-render";
  render::SceneGeometry geometry = render::scene_geometry(scene);
  geometry.bounds = bench_bounds(a.grains);
  render::SyntheticGrainOptions so;
  so.count = std::size_t(a.grains), so.radius = 0.002, so.seed = 1;
  const std::vector<GrainInstance> grains = render::synthetic_grains(geometry.bounds, so);

  RenderSession session = open_render_session(a.view);
  render::GlRenderer& r = *session.renderer;
  render::FrameInfo info;
  const render::RenderScene frame = render::build_render_scene(geometry, view, info, render::max_speed(grains.data(), grains.size()));

  // One frame's worth of work: fill the instance buffer, draw, read back.
  std::function<void()> fill = [&] { r.upload_instances(grains.data(), grains.size()); };
#ifdef SANDGLASS_RENDER_CUDA_INTEROP
  std::unique_ptr<render::DeviceInstances> device;
  std::unique_ptr<render::CudaInstanceBuffer> buffer;
  if (a.backend == "cuda") {
    device = std::make_unique<render::DeviceInstances>(grains.data(), grains.size());
    buffer = std::make_unique<render::CudaInstanceBuffer>(r);
    fill = [&] { buffer->fill(grains.size(), [&](GrainInstance* d) { device->copy_to(d); }); };
  }
#else
  if (a.backend == "cuda") throw std::runtime_error("--backend cuda: this build has no CUDA–OpenGL interop (built without CUDA)");
#endif
  double fill_s = 0, draw_s = 0;
  for (int f = -2; f < a.frames; ++f) {  // two warm-up frames (shader and buffer set-up)
    auto t0 = std::chrono::steady_clock::now();
    fill();
    const double t_fill = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    r.draw(frame, grains.size());
    const render::RgbaImage img = r.read_pixels();
    const double t_draw = seconds_since(t0);
    if (f >= 0) fill_s += t_fill, draw_s += t_draw;
  }
  std::printf("bench-render %ld grains, %dx%d, %d samples, %d frames, %s grains, on %s\n", a.grains, view.width, view.height,
              view.samples, a.frames, a.backend == "cpu" ? "host-uploaded" : "interop", session.context->description().c_str());
  std::printf("fill         %.3f ms/frame\n", 1e3 * fill_s / a.frames);
  std::printf("draw+read    %.3f ms/frame = %.2f frames/s\n", 1e3 * draw_s / a.frames, a.frames / draw_s);
  std::printf("all          %.2f frames/s (fill + draw + readback)\n", a.frames / (fill_s + draw_s));
  return 0;
}

}  // namespace sg::app
