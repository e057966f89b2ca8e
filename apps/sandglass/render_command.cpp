#include "apps/sandglass/render_command.h"
#include "apps/sandglass/render_args.h"

#include <cctype>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>

#include "apps/sandglass/snapshot_drawing.h"
#include "core/io/vtu_writer.h"
#include "core/state/drawn_free_fall.h"
#include "core/stats/fields_file.h"
#include "gui/frame_overlays.h"
#include "render/synthetic_grains.h"
#ifdef SANDGLASS_RENDER_CUDA_INTEROP
#include "render/gl/cuda_instance_buffer.h"
#endif

namespace sg::app {

void add_render_command_options(CLI::App& cmd, RenderCommandArgs& a) {
  cmd.add_option("snapshot", a.snapshot, "Snapshot written by sandglass run")->required()->check(CLI::ExistingFile);
  cmd.add_option("-o,--output", a.output, "PNG to write")
      ->required()
      ->check(CLI::Validator(
          [](std::string& path) {
            std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
            for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            return ext == ".png" ? std::string() : "\"" + path + "\": render writes PNG only; name the file *.png";
          },
          "FILE.png"));
  cmd.add_option(
         "--scene", a.scene,
         "The run's scene file (default: the scene the snapshot carries; needed only for a snapshot without one)")
      ->check(CLI::ExistingFile);
  add_render_options(&cmd, a.view, true);
  cmd.add_option("--fields", a.fields,
                 "The run's fields.csv for --heat-map (default: RUN/fields.csv for a snapshot in RUN/snapshots/)");
  cmd.add_option("--heat-field", a.heat_field, "The heat map's field: free-fall (default), contacts, vz or vx")
      ->check(CLI::IsMember({"free-fall", "contacts", "vz", "vx"}));
}

namespace {
// Every grain must be drawable: a NaN or far-flung position (which would be dropped, or shrink the
// framed scene to nothing) or a radius that is not a length is refused, naming the grain.
void check_drawable(const ParticleState& s, const std::string& path) {
  constexpr double kFar = 1e6;  // m: no hopper is a thousand kilometres across
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double c[3] = {s.x[i], s.y[i], s.z[i]};
    const char* what = nullptr;
    double value = 0;
    for (int k = 0; k < 3 && !what; ++k)
      if (!std::isfinite(c[k]) || std::abs(c[k]) > kFar) what = "position", value = c[k];
    if (!what && !(s.radius[i] > 0 && s.radius[i] < kFar)) what = "radius", value = s.radius[i];
    if (!what) continue;
    char msg[256];
    std::snprintf(msg, sizeof msg, "%s: grain %zu (id %d) has %s %g m; ", path.c_str(), i, s.id[i], what, value);
    throw std::runtime_error(std::string(msg) +
                             (what[0] == 'p' ? "positions must be finite and within 1e6 m"
                                             : "radii must be > 0 and below 1e6 m") +
                             ": the snapshot is damaged, or not of a run");
  }
}
}  // namespace

int render_command(const RenderCommandArgs& a) {
  view_options(a.view);  // the flags' mistakes before the snapshot is read
  double time = 0;
  SnapshotExtras extras;
  const ParticleState state = read_vtu(a.snapshot, &time, &extras);
  check_drawable(state, a.snapshot);
  SnapshotDrawing drawing = snapshot_drawing(a.snapshot, a.scene, state, extras);
  for (const auto& w : drawing.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const Scene& scene = drawing.scene;
  std::vector<GrainInstance> grains(state.size());
  pack_grain_instances(make_host_view(state), scene.gravity, grains.data());
  // The run's free-fall flags (the rule of grain_instance.h, at the run's ε), where the snapshot has them.
  for (std::size_t i = 0; i < extras.free_fall.size(); ++i)
    grains[i].free_fall_deviation = extras.free_fall[i] ? 0.0f : float(kNotFalling);
  // A hopper or silo is framed by its walls, as the run's frames are; other scenes by the grains too.
  const render::SceneGeometry geometry = scene.hopper ? render::scene_geometry(scene)
                                                      : render::scene_geometry(scene, grains.data(), grains.size());
  render::ViewOptions view = view_options(a.view, geometry);
  if (!view.speed_range) view.speed_range = drawing.speed_range;  // the run's frames' --speed-range
  view.highlight_free_fall = !extras.free_fall.empty();           // no flags: no grain can be marked

  RenderSession session = open_render_session(a.view);
  render::FrameInfo info;
  info.time = time;
  if (a.view.heat_map) {
    // The run's time average (its fields.csv) over the snapshot's grains.
    const std::string fields =
        !a.fields.empty() ? a.fields
                          : (std::filesystem::path(a.snapshot).parent_path().parent_path() / "fields.csv").string();
    if (!std::filesystem::exists(fields))
      throw std::runtime_error("--heat-map: no " + fields + " (a run with statistics writes fields.csv beside " +
                               "snapshots/); give the run's fields file with --fields");
    const FieldKind kind = a.heat_field == "contacts" ? FieldKind::Contacts
                           : a.heat_field == "vz"     ? FieldKind::VerticalVelocity
                           : a.heat_field == "vx"     ? FieldKind::HorizontalVelocity
                                                      : FieldKind::FreeFall;
    info.heat_map = read_field_grid(fields, kind, scene.statistics.epsilon, scene.statistics.min_samples);
    info.heat_map_shown = gui::bed_cells(read_field_grid(fields, FieldKind::Contacts, scene.statistics.epsilon,
                                                         scene.statistics.min_samples));
    info.heat_map_title = gui::field_title(kind);
    info.heat_map_range = gui::field_range(kind, scene);
  }
  // The outlet as the snapshot records it, else as the scene's schedule has it.
  info.outlet_open = drawing.outlet_open.value_or(scene.hopper && time >= scene.hopper->settle_time);
  session.renderer->upload_instances(grains.data(), grains.size());
  session.renderer->draw(render::build_render_scene(geometry, view, info,
                                                    render::max_speed(grains.data(), grains.size())),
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

}  // namespace

void add_bench_render_options(CLI::App& cmd, BenchRenderArgs& a) {
  cmd.add_option("--grains", a.grains, "Grains (default 100000)")->check(CLI::Range(1L, 100000000L));
  cmd.add_option("--frames", a.frames, "Frames timed (default 30)")->check(CLI::Range(1, 100000));
  cmd.add_option("--backend", a.backend, "cpu (host upload, default) or cuda (CUDA–GL interop)")
      ->check(CLI::IsMember({"cpu", "cuda"}));
  add_render_options(&cmd, a.view, false);
  add_readback_option(&cmd, a.view);
  cmd.add_flag("!--no-gpu-timing", a.gpu_timing, "Do not time the GPU phases (GL timestamp queries)");
}

int bench_render_command(const BenchRenderArgs& a) {
  if (a.grains < 1) throw std::invalid_argument("--grains " + std::to_string(a.grains) + ": must be ≥ 1");
  if (a.frames < 1) throw std::invalid_argument("--frames " + std::to_string(a.frames) + ": must be ≥ 1");
  const render::ViewOptions view = view_options(a.view);
  Scene scene;
  scene.name = "bench-render";
  render::SceneGeometry geometry = render::scene_geometry(scene);
  geometry.bounds = bench_bounds(a.grains);
  geometry.three_dimensional = false;  // a quasi-2D hopper: the front view unless --camera says otherwise
  render::SyntheticGrainOptions so;
  so.count = std::size_t(a.grains), so.radius = 0.002, so.seed = 1;
  const std::vector<GrainInstance> grains = render::synthetic_grains(geometry.bounds, so);
  geometry.largest_radius = so.radius;

  RenderSession session = open_render_session(a.view);
  render::GlRenderer& r = *session.renderer;
  render::FrameInfo info;
  const render::RenderScene frame = render::build_render_scene(geometry, view, info,
                                                               render::max_speed(grains.data(), grains.size()));

  // One frame's worth of work: fill the instance buffer, draw, read back, hand the pixels on.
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
  if (a.backend == "cuda")
    throw std::runtime_error("--backend cuda: this build has no CUDA–OpenGL interop (built without CUDA)");
#endif
  // What a frame sink does first with a frame (the movie encoder's push()): copy it into its own memory.
  std::vector<std::uint8_t> sink_frame;
  std::int64_t delivered = 0;
  double deliver_s = 0;
  const auto deliver = [&](const std::uint8_t* rgba, std::size_t stride, int width, int height, std::int64_t index) {
    const auto t0 = std::chrono::steady_clock::now();
    if (index != delivered)
      throw std::logic_error("bench-render: frame " + std::to_string(index) + " arrived out of order");
    const std::size_t row = std::size_t(width) * 4;
    sink_frame.resize(row * std::size_t(height));
    for (int y = 0; y < height; ++y)
      std::memcpy(&sink_frame[row * std::size_t(y)], rgba + stride * std::size_t(y), row);
    ++delivered;
    deliver_s += seconds_since(t0);
  };
  std::unique_ptr<render::FrameReadback> readback;
  if (a.view.readback_buffers > 0)
    readback = std::make_unique<render::FrameReadback>(
        r, a.view.readback_buffers,
        [&](const std::uint8_t* rgba, std::size_t stride, int w, int h, const render::FrameReadback::Tag& tag) {
          deliver(rgba, stride, w, h, tag.index);
        },
        render::FrameReadback::Delivery::OwnThread);  // as `sandglass run` does
  render::RgbaImage image;                            // the synchronous path reads into this
  r.set_gpu_timing(a.gpu_timing);

  double fill_s = 0, draw_s = 0, read_s = 0, wall_s = 0;
  std::int64_t index = 0;
  const auto one_frame = [&] {
    auto t = std::chrono::steady_clock::now();
    fill();
    fill_s += seconds_since(t);
    t = std::chrono::steady_clock::now();
    r.draw(frame, grains.size());
    draw_s += seconds_since(t);
    t = std::chrono::steady_clock::now();
    if (readback) {
      readback->read({index++, 0.0});
    } else {
      r.read_pixels(image);
      deliver(image.pixels.data(), std::size_t(image.width) * 4, image.width, image.height, index++);
    }
    read_s += seconds_since(t);
  };
  // Two warm-up frames (shader and buffer set-up), delivered before the clock starts.
  for (int f = 0; f < 2; ++f) one_frame();
  if (readback) readback->flush();
  if (r.gpu_timeline()) r.gpu_timeline()->reset();
  fill_s = draw_s = read_s = deliver_s = 0;
  const render::FrameReadback::Stats before = readback ? readback->stats() : render::FrameReadback::Stats{};
  const auto start = std::chrono::steady_clock::now();
  for (int f = 0; f < a.frames; ++f) one_frame();
  auto t = std::chrono::steady_clock::now();
  if (readback) readback->flush();  // the last frames
  read_s += seconds_since(t);
  wall_s = seconds_since(start);
  const std::optional<render::GpuPhaseTimes> gpu =
      r.gpu_timeline() ? std::optional<render::GpuPhaseTimes>(r.gpu_timeline()->collect()) : std::nullopt;
  r.set_gpu_timing(false);
  // Every frame is the same picture: the last one handed on must be what a synchronous read gives.
  bool same_pixels = true;
  if (readback) {
    r.read_pixels(image);
    same_pixels = image.pixels == sink_frame;
  }

  const double n = a.frames;
  const float sprite_px = r.point_sprite_px(frame, frame.camera);
  const std::string primitive = sprite_px > 0 ? "point sprites (" + std::to_string(int(std::lround(sprite_px))) + " px)"
                                              : "instanced quads";
  std::printf("bench-render %ld grains, %dx%d, %d samples, %d frames, %s grains as %s, %s, on %s\n", a.grains,
              view.width, view.height, view.samples, a.frames, a.backend == "cpu" ? "host-uploaded" : "interop",
              primitive.c_str(),
              readback ? ("pipelined readback (" + std::to_string(readback->buffers()) + " pixel buffers)").c_str()
                       : "synchronous readback",
              session.context->description().c_str());
  if (gpu) {
    const render::GpuPhaseTimes& g = *gpu;
    double total = 0;
    std::printf("GPU ms/frame");
    for (int p = 0; p < render::kGpuPhaseCount; ++p) {
      const auto phase = render::GpuPhase(p);
      std::printf("%s %s %.3f", p ? "," : "", render::gpu_phase_name(phase), g.mean_ms(phase));
      total += g.mean_ms(phase);
    }
    std::printf(" = %.3f ms (GL timestamps, mean of %lld frames)\n", total, static_cast<long long>(g.frames_timed));
  }
  std::printf("CPU ms/frame fill %.3f, draw calls %.3f, readback %.3f", 1e3 * fill_s / n, 1e3 * draw_s / n,
              1e3 * read_s / n);
  if (readback) {
    const render::FrameReadback::Stats st = readback->stats();
    std::printf(" (waiting %.3f in %lld waits, map + unmap %.3f); copying each frame out %.3f on the delivery thread\n",
                1e3 * (st.wait_s - before.wait_s) / n, static_cast<long long>(st.waits - before.waits),
                1e3 * (st.map_s - before.map_s) / n, 1e3 * deliver_s / n);
  } else {
    std::printf(" (of it copying each frame out %.3f)\n", 1e3 * deliver_s / n);
  }
  std::printf("fill         %.3f ms/frame\n", 1e3 * fill_s / n);
  std::printf("draw+read    %.3f ms/frame = %.2f frames/s\n", 1e3 * (draw_s + read_s) / n, n / (draw_s + read_s));
  if (readback)
    std::printf("pixels       the pipelined frame %s the synchronous read\n", same_pixels ? "equals" : "DIFFERS FROM");
  std::printf("all          %.2f frames/s (fill + draw + readback + copy out, %d frames in %.3f s)\n", n / wall_s,
              a.frames, wall_s);
  return same_pixels ? 0 : 1;
}

}  // namespace sg::app
