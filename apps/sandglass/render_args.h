// The renderer's command-line options, shared by `run --frames`, `render` and `bench-render`, and the
// frame recorder that draws a running simulation every T simulated seconds into a FrameSink.
#pragma once

#include <CLI/CLI.hpp>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "core/sim/simulation.h"
#include "render/gl/frame_readback.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_renderer.h"
#include "render/image.h"
#include "render/scene_builder.h"

namespace sg::app {

// Wall-clock seconds since t.
double seconds_since(std::chrono::steady_clock::time_point t);

struct RenderArgs {
  std::string size = "1280x720";  // --size WxH, px
  std::string colour_map = "viridis";
  std::string speed_range;      // --speed-range LO:HI in m/s; empty = auto
  std::string gl = "auto";      // --gl
  std::string camera = "auto";  // --camera auto|front|orbit
  int samples = 4;
  bool heat_map = false;               // --heat-map: the free-fall fraction behind the grains
  bool hud = true, colour_bar = true;  // --no-hud, --no-colour-bar
  bool dim_recycled = false;           // --dim-recycled
  std::string region;                  // --region X0:X1,Z0:Z1 (m); empty: the whole scene
  bool inset = false;                  // --inset
  int readback_buffers = 3;            // --readback-buffers: pixel-pack buffers in flight; 0 = synchronous
};

// Adds --size, --colour-map, --speed-range, --gl, --camera, --samples, --no-hud, --no-colour-bar (and
// --heat-map if `heat_map`).
void add_render_options(CLI::App* cmd, RenderArgs& args, bool heat_map);
// Adds --readback-buffers (commands that draw frame after frame).
void add_readback_option(CLI::App* cmd, RenderArgs& args);
// The view described by the flags; throws std::invalid_argument naming the flag and what is allowed.
// `--size auto` or `auto:H` (H px high, default 720) leaves the width to view_options(args, geometry).
render::ViewOptions view_options(const RenderArgs& args);
// The same, with an automatic width fitted to the scene (render::fitted_width).
render::ViewOptions view_options(const RenderArgs& args, const render::SceneGeometry& geometry);
// The --speed-range of the flags, m/s (none: the automatic range), for the snapshots of a run that draws
// frames: they record it, so that `sandglass render` colours them as the frames.
std::optional<std::pair<double, double>> frame_speed_range(const RenderArgs& args);
// "1920x1080" → width, height; throws std::invalid_argument naming --size.
void parse_size(const std::string& text, int& width, int& height);

// A context on the platform of --gl / SANDGLASS_GL, and a renderer in it.
struct RenderSession {
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<render::GlRenderer> renderer;
};
RenderSession open_render_session(const RenderArgs& args, int cuda_device = 0);

// Draws `sim` into `sink` at t = 0, T, 2T, …: call capture_due() between slices of the run, finish()
// after the last. With readback buffers (the default), capture_due() only issues the frame's GL work
// and the copy into a pixel-pack buffer, and returns: the run's next steps overlap the GPU's drawing
// and readback, and the frame reaches the sinks, in order, at a later capture_due() (or at finish()).
class FrameRecorder {
 public:
  // Every frame goes to each of `sinks` (PNG frames, a movie), which must have the frame size of `args`.
  FrameRecorder(const RenderArgs& args, double every, Simulation& sim, std::vector<render::FrameSink*> sinks);
  ~FrameRecorder();
  // The simulated time of the next frame, s.
  double next_time() const { return next_index_ * every_; }
  // Draws a frame if the simulation has reached next_time().
  void capture_due();
  // Hands the frames still being read back to the sinks (does not finish the sinks).
  void finish();
  int frames() const { return next_index_; }
  std::string description() const;

  // Wall time the run's thread spent, s: opening the context and the renderer, and in capture_due() and
  // finish() — filling the instance buffer, describing the frame (FrameInfo, RenderScene), issuing the
  // draw calls, and the readback (synchronous: the read and the sinks; pipelined: starting the copy,
  // mapping and unmapping, waiting for pixels or the delivery thread).
  struct Times {
    double set_up_s = 0, fill_s = 0, describe_s = 0, draw_s = 0, readback_s = 0, waiting_s = 0;
    double per_frame_s() const { return fill_s + describe_s + draw_s + readback_s; }
  };
  Times times() const;

 private:
  render::FrameInfo frame_info() const;
  void deliver(const std::uint8_t* rgba, std::size_t stride_bytes, double time_s);

  render::ViewOptions view_;
  double every_;
  Simulation& sim_;
  std::vector<render::FrameSink*> sinks_;
  RenderSession session_;
  render::SceneGeometry geometry_;
  bool heat_map_;
  int next_index_ = 0;
  std::vector<GrainInstance> host_grains_;
  std::unique_ptr<render::FrameReadback> readback_;  // null: synchronous readback into frame_
  render::RgbaImage frame_;
  Times times_;
  struct Interop;
  std::unique_ptr<Interop> interop_;  // CUDA backend with CUDA–GL interop: grains packed on the device
};

}  // namespace sg::app
