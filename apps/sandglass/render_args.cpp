#include "apps/sandglass/render_args.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "gui/frame_overlays.h"
#ifdef SANDGLASS_RENDER_CUDA_INTEROP
#include "render/gl/cuda_instance_buffer.h"
#endif

namespace sg::app {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

namespace {

// A check of one text flag at parse time (so that a bad value is CLI11's exit code, before any work):
// the view made from that flag alone must be valid.
CLI::Validator view_check(std::string RenderArgs::*field) {
  return CLI::Validator(
      [field](std::string& text) {
        RenderArgs a;
        a.*field = text;
        try {
          view_options(a);
        } catch (const std::exception& e) {
          const std::string why = e.what();  // "--size \"12\": ..."; CLI11 names the flag itself
          return why.rfind("--", 0) == 0 && why.find(' ') != std::string::npos ? why.substr(why.find(' ') + 1) : why;
        }
        return std::string();
      },
      "");
}
}  // namespace

void add_render_options(CLI::App* cmd, RenderArgs& a, bool heat_map) {
  cmd->add_option(
         "--size", a.size,
         "Frame size WxH in pixels (default 1280x720), or auto[:H]: H px high (720), as wide as the scene needs")
      ->check(view_check(&RenderArgs::size));
  cmd->add_option("--colour-map", a.colour_map, "Speed colour map: viridis (default) or turbo")
      ->check(CLI::IsMember({"viridis", "turbo"}));
  cmd->add_option("--speed-range", a.speed_range,
                  "Fixed colour range LO:HI in m/s (default: 0 … a round number above sqrt(2 g D0) for a hopper)")
      ->check(view_check(&RenderArgs::speed_range));
  cmd->add_option("--gl", a.gl, "OpenGL platform: auto, egl-device, egl-surfaceless, osmesa (or SANDGLASS_GL)")
      ->check(CLI::IsMember({"auto", "egl-device", "egl-surfaceless", "osmesa"}));
  cmd->add_option("--camera", a.camera, "auto (front for quasi-2D, orbit for 3D), front or orbit")
      ->check(CLI::IsMember({"auto", "front", "orbit"}));
  cmd->add_option("--samples", a.samples, "Multisampling, 1 (none) … 16 (default 4)")->check(CLI::Range(1, 16));
  cmd->add_flag("!--no-hud", a.hud, "No panel of scene, time, grains and flow rate");
  cmd->add_flag("!--no-colour-bar", a.colour_bar, "No colour bar (the scene then takes the whole width)");
  cmd->add_option("--region", a.region,
                  "Frame only X0:X1,Z0:Z1 (m), e.g. -0.06:0.06,-0.01:0.05 for the outlet region (default: all)")
      ->check(view_check(&RenderArgs::region));
  cmd->add_flag("--inset", a.inset,
                "A magnified inset of the outlet region with every arch and the ideal semicircle, h/D0 of each");
  cmd->add_flag("--dim-recycled", a.dim_recycled,
                "Draw the grains below the outlet and the recycled ones falling onto the fill at 30 % brightness");
  if (heat_map) cmd->add_flag("--heat-map", a.heat_map, "Draw the free-fall fraction field behind the grains");
}

void add_readback_option(CLI::App* cmd, RenderArgs& a) {
  cmd->add_option(
         "--readback-buffers", a.readback_buffers,
         "Pixel-pack buffers for the asynchronous frame readback, 1 … 8; 0: synchronous glReadPixels (default 3)")
      ->check(CLI::Range(0, 8));
}

void parse_size(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  std::size_t used_w = 0, used_h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    width = std::stoi(text.substr(0, x), &used_w);
    height = std::stoi(text.substr(x + 1), &used_h);
  } catch (const std::exception&) {
    used_w = 0;
  }
  if (x == std::string::npos || used_w != x || used_h != text.size() - x - 1)
    throw std::invalid_argument("--size \"" + text + "\": expected WIDTHxHEIGHT in pixels, e.g. 1920x1080");
}

namespace {
// "auto" or "auto:H": the height, 16 … 16384 px; 0 for a fixed WxH size.
int auto_height(const std::string& size) {
  if (size == "auto") return 720;
  if (size.rfind("auto:", 0) != 0) return 0;
  std::size_t used = 0;
  int h = 0;
  try {
    h = std::stoi(size.substr(5), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != size.size() - 5 || h < 16 || h > 16384)
    throw std::invalid_argument("--size \"" + size + "\": expected auto, auto:HEIGHT (16 … 16384 px) or WIDTHxHEIGHT");
  return h;
}
}  // namespace

render::ViewOptions view_options(const RenderArgs& a, const render::SceneGeometry& geometry) {
  render::ViewOptions v = view_options(a);
  if (auto_height(a.size) > 0) v.width = render::fitted_width(geometry, v);
  return v;
}

render::ViewOptions view_options(const RenderArgs& a) {
  render::ViewOptions v;
  if (const int h = auto_height(a.size); h > 0) v.width = h, v.height = h;  // the width comes with the scene
  else parse_size(a.size, v.width, v.height);
  v.samples = a.samples;
  v.hud = a.hud, v.colour_bar = a.colour_bar, v.dim_recycled = a.dim_recycled;
  v.inset = a.inset;
  v.colour_map = render::parse_colour_map(a.colour_map, "--colour-map");
  if (!a.speed_range.empty()) {
    const std::size_t colon = a.speed_range.find(':');
    char* end = nullptr;
    render::ColourRange r;
    bool ok = colon != std::string::npos;
    if (ok) {
      r.min = std::strtod(a.speed_range.c_str(), &end);
      ok = end == a.speed_range.c_str() + colon;
      r.max = std::strtod(a.speed_range.c_str() + colon + 1, &end);
      ok = ok && *end == '\0' && colon + 1 < a.speed_range.size();
    }
    if (!ok) throw std::invalid_argument("--speed-range \"" + a.speed_range + "\": expected LO:HI in m/s, e.g. 0:1.5");
    if (!std::isfinite(r.min) || !std::isfinite(r.max))
      throw std::invalid_argument("--speed-range \"" + a.speed_range + "\": LO and HI must be finite numbers in m/s");
    v.speed_range = r;
  }
  if (!a.region.empty()) {
    double r[4];
    char tail = 0;
    if (std::sscanf(a.region.c_str(), "%lf:%lf,%lf:%lf%c", &r[0], &r[1], &r[2], &r[3], &tail) != 4)
      throw std::invalid_argument("--region \"" + a.region +
                                  "\": expected X0:X1,Z0:Z1 in m, e.g. -0.06:0.06,-0.01:0.05");
    if (!std::all_of(r, r + 4, [](double x) { return std::isfinite(x); }))
      throw std::invalid_argument("--region \"" + a.region + "\": every bound must be a finite number in m");
    v.region = render::ViewOptions::Region{r[0], r[1], r[2], r[3]};
  }
  v.camera = a.camera == "front"   ? render::ViewOptions::CameraKind::Front
             : a.camera == "orbit" ? render::ViewOptions::CameraKind::Orbit
                                   : render::ViewOptions::CameraKind::Auto;
  const std::vector<std::string> problems = v.validate();
  if (!problems.empty()) throw std::invalid_argument(problems.front());
  return v;
}

std::optional<std::pair<double, double>> frame_speed_range(const RenderArgs& a) {
  const std::optional<render::ColourRange> r = view_options(a).speed_range;
  if (!r) return std::nullopt;
  return std::pair{r->min, r->max};
}

RenderSession open_render_session(const RenderArgs& a, int cuda_device) {
  RenderSession s;
  render::GlContextRequest request;
  request.platform = render::parse_gl_platform(a.gl, "--gl");
  request.cuda_device = cuda_device;
  s.context = render::create_gl_context(request);
  s.renderer = std::make_unique<render::GlRenderer>(*s.context);
  return s;
}

#ifdef SANDGLASS_RENDER_CUDA_INTEROP
struct FrameRecorder::Interop {
  explicit Interop(render::GlRenderer& r) : buffer(r) {}
  render::CudaInstanceBuffer buffer;
};
#else
struct FrameRecorder::Interop {};
#endif

FrameRecorder::FrameRecorder(const RenderArgs& a, double every, Simulation& sim, std::vector<render::FrameSink*> sinks)
    : every_(every), sim_(sim), sinks_(std::move(sinks)), heat_map_(a.heat_map) {
  const auto start = std::chrono::steady_clock::now();
  session_ = open_render_session(a);
  geometry_ = render::scene_geometry(sim.scene());
  view_ = view_options(a, geometry_);
#ifdef SANDGLASS_RENDER_CUDA_INTEROP
  if (sim.backend().name().rfind("cuda", 0) == 0) interop_ = std::make_unique<Interop>(*session_.renderer);
#endif
  if (a.readback_buffers > 0)
    readback_ = std::make_unique<render::FrameReadback>(
        *session_.renderer, a.readback_buffers,
        [this](const std::uint8_t* rgba, std::size_t stride, int, int, const render::FrameReadback::Tag& tag) {
          deliver(rgba, stride, tag.time_s);
        },
        render::FrameReadback::Delivery::OwnThread);  // the sinks' copies and PNG encoding off the run's thread
  times_.set_up_s = seconds_since(start);
}

FrameRecorder::~FrameRecorder() = default;

std::string FrameRecorder::description() const {
  return session_.context->description() +
         (interop_ ? ", grains through CUDA–GL interop" : ", grains uploaded from the host") +
         (readback_ ? ", readback through " + std::to_string(readback_->buffers()) + " pixel buffers"
                    : ", synchronous readback");
}

void FrameRecorder::deliver(const std::uint8_t* rgba, std::size_t stride_bytes, double time_s) {
  for (render::FrameSink* sink : sinks_) sink->push(rgba, stride_bytes, time_s);
}

void FrameRecorder::finish() {
  const auto start = std::chrono::steady_clock::now();
  if (readback_) readback_->flush();
  times_.readback_s += seconds_since(start);
}

FrameRecorder::Times FrameRecorder::times() const {
  Times t = times_;
  if (readback_) t.waiting_s = readback_->stats().wait_s;
  return t;
}

render::FrameInfo FrameRecorder::frame_info() const {
  gui::FrameOverlays overlays;
  overlays.flow_window = std::max(0.1, every_);  // at least one frame interval
  overlays.heat_map = heat_map_;
  return gui::frame_info_of(sim_, overlays);
}

void FrameRecorder::capture_due() {
  const double now = double(sim_.steps()) * sim_.scene().dt;
  if (now < next_time() - 0.5 * sim_.scene().dt) return;
  auto start = std::chrono::steady_clock::now();
  Backend& backend = sim_.backend();
  const std::size_t n = backend.grain_count();
  double top_speed = 0;
#ifdef SANDGLASS_RENDER_CUDA_INTEROP
  if (interop_) {
    interop_->buffer.fill(n, [&](GrainInstance* d) {
      backend.pack_instances(d, MemorySpace::Device, sim_.scene().gravity);
    });
    top_speed = -1;  // the grains' speeds stay on the device: not known here
  }
#endif
  if (!interop_) {
    host_grains_.resize(n);
    backend.pack_instances(host_grains_.data(), MemorySpace::Host, sim_.scene().gravity);
    session_.renderer->upload_instances(host_grains_.data(), n);
    top_speed = render::max_speed(host_grains_.data(), n);
  }
  times_.fill_s += seconds_since(start);
  start = std::chrono::steady_clock::now();
  const render::RenderScene scene = render::build_render_scene(geometry_, view_, frame_info(), top_speed);
  times_.describe_s += seconds_since(start);
  start = std::chrono::steady_clock::now();
  session_.renderer->draw(scene, n);
  times_.draw_s += seconds_since(start);
  start = std::chrono::steady_clock::now();
  if (readback_) {
    readback_->read({next_index_, now});  // also hands the earlier frames that are ready to the sinks
  } else {
    session_.renderer->read_pixels(frame_);
    times_.waiting_s += seconds_since(start);
    deliver(frame_.pixels.data(), std::size_t(frame_.width) * 4, now);
  }
  times_.readback_s += seconds_since(start);
  ++next_index_;
}

}  // namespace sg::app
