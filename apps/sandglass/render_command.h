// `sandglass render SNAPSHOT.vtu -o frame.png` (a saved state as a picture) and `sandglass bench-render`
// (frames per second of draw + readback for N grains, pipelined or synchronous, with the GPU time of
// each phase).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "apps/sandglass/render_args.h"

namespace sg::app {

struct RenderCommandArgs {
  std::string snapshot;                  // .vtu written by `sandglass run`
  std::string output;                    // PNG
  std::string scene;                     // optional scene file for the walls and framing
  std::string fields;                    // --fields: the run's fields.csv for --heat-map (default: beside snapshots/)
  std::string heat_field = "free-fall";  // --heat-field: free-fall, contacts, vz or vx
  RenderArgs view;                       // view.heat_map: --heat-map
};
void add_render_command_options(CLI::App& cmd, RenderCommandArgs& args);
int render_command(const RenderCommandArgs& args);

struct BenchRenderArgs {
  long grains = 100000;
  int frames = 30;
  std::string backend = "cpu";  // cpu: host upload; cuda: CUDA–GL interop (builds with CUDA)
  bool gpu_timing = true;       // per-phase GPU times from GL timestamp queries (--no-gpu-timing: off)
  RenderArgs view = full_hd();  // --size defaults to 1920x1080 here; --readback-buffers 0: synchronous

  static RenderArgs full_hd() {
    RenderArgs v;
    v.size = "1920x1080";
    return v;
  }
};
void add_bench_render_options(CLI::App& cmd, BenchRenderArgs& args);
int bench_render_command(const BenchRenderArgs& args);

}  // namespace sg::app
