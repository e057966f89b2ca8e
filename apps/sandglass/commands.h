// The `sandglass` sub-commands.
#pragma once

#include <optional>
#include <string>

#include "apps/sandglass/render_args.h"

namespace sg::app {

struct RunArgs {
  std::string scene;             // path; empty = the embedded default scene
  std::string backend = "auto";  // cpu | cuda | auto
  std::string out;               // output folder; empty = sandglass-output/<scene name>
  std::optional<double> time;    // override of time.end_time, s
  std::optional<std::string> seed;  // override of the scene's seed (decimal digits); the hopper is filled again
  int threads = 0;               // CPU threads; 0 = all cores
  bool snapshots = true;
  std::string precision;         // CUDA: float | double ("" = float)
  std::string frames;            // --frames DIR: PNG frames every `every` simulated seconds ("" = none)
  double every = 0;              // s (0 with --movie: 1/fps)
  std::string movie;             // --movie FILE.mp4 ("" = none)
  int fps = 30;                  // --fps: movie frames per second
  RenderArgs view;               // --size, --colour-map, --gl, …
};

int run_command(const RunArgs& args);
int check_command(const std::string& scene);
int print_default_scene();

}  // namespace sg::app
