// The renderer's command-line options, shared by `run --frames`, `render` and `bench-render`, and the
// frame recorder that draws a running simulation every T simulated seconds into a FrameSink.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>

#include "core/sim/simulation.h"
#include "render/gl/gl_context.h"
#include "render/gl/gl_renderer.h"
#include "render/image.h"
#include "render/scene_builder.h"

namespace sg::app {

struct RenderArgs {
  std::string size = "1280x720";     // --size WxH, px
  std::string colour_map = "viridis";
  std::string speed_range;           // --speed-range LO:HI in m/s; empty = auto
  std::string gl = "auto";           // --gl
  std::string camera = "auto";       // --camera auto|front|orbit
  int samples = 4;
  bool heat_map = false;             // --heat-map: the free-fall fraction behind the grains
};

// Adds --size, --colour-map, --speed-range, --gl, --camera, --samples (and --heat-map if `heat_map`).
void add_render_options(CLI::App* cmd, RenderArgs& args, bool heat_map);
// The view described by the flags; throws std::invalid_argument naming the flag and what is allowed.
render::ViewOptions view_options(const RenderArgs& args);
// "1920x1080" → width, height; throws std::invalid_argument naming --size.
void parse_size(const std::string& text, int& width, int& height);

// A context on the platform of --gl / SANDGLASS_GL, and a renderer in it.
struct RenderSession {
  std::unique_ptr<render::GlContext> context;
  std::unique_ptr<render::GlRenderer> renderer;
};
RenderSession open_render_session(const RenderArgs& args, int cuda_device = 0);

// Draws `sim` into `sink` at t = 0, T, 2T, …: call capture_due() between slices of the run.
class FrameRecorder {
 public:
  // Every frame goes to each of `sinks` (PNG frames, a movie), which must have the frame size of `args`.
  FrameRecorder(const RenderArgs& args, double every, Simulation& sim, std::vector<render::FrameSink*> sinks);
  ~FrameRecorder();
  // The simulated time of the next frame, s.
  double next_time() const { return next_index_ * every_; }
  // Draws a frame if the simulation has reached next_time().
  void capture_due();
  int frames() const { return next_index_; }
  std::string description() const;

 private:
  render::FrameInfo frame_info() const;

  render::ViewOptions view_;
  double every_;
  Simulation& sim_;
  std::vector<render::FrameSink*> sinks_;
  RenderSession session_;
  render::SceneGeometry geometry_;
  bool heat_map_;
  int next_index_ = 0;
  std::vector<GrainInstance> host_grains_;
  struct Interop;
  std::unique_ptr<Interop> interop_;  // CUDA backend with CUDA–GL interop: grains packed on the device
};

}  // namespace sg::app
