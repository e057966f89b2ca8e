// `sandglass run`, `sandglass check` and `sandglass default-scene`.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "apps/sandglass/render_args.h"

namespace sg::app {

struct RunArgs {
  std::string scene;                // path; empty = the embedded default scene
  std::string backend = "auto";     // cpu | cuda | auto
  std::string out;                  // output folder; empty = sandglass-output/<scene name>
  std::optional<double> time;       // override of time.end_time, s
  std::optional<std::string> seed;  // override of the scene's seed (decimal digits); the hopper is filled again
  std::optional<int> replicas;      // --replicas N: N replicas of the scene in one run (seeds seed + r)
  int threads = 0;                  // CPU threads; 0 = all cores
  bool snapshots = true;
  std::string precision;  // CUDA: float | double ("" = float)
  std::string frames;     // --frames DIR: PNG frames every `every` simulated seconds ("" = none)
  double every = 0;       // s (0 with --movie: 1/fps)
  std::string movie;      // --movie FILE.mp4 ("" = none)
  int fps = 30;           // --fps: movie frames per second
  RenderArgs view;        // --size, --colour-map, --gl, …
  // Checkpoints (apps/sandglass/run_checkpoints.h).
  bool overwrite = false;                       // --overwrite: clear an earlier run's outputs in the folder
  std::string resume;                           // --resume DIR: continue DIR's run from its checkpoint
  std::string from;                             // --from FILE: a new run from a checkpoint's state
  std::optional<std::string> outlet;            // --outlet W (with --from): "6d" or metres
  std::optional<std::string> checkpoint_every;  // override of output.checkpoint_every
};

struct CheckArgs {
  std::string scene;  // path; empty = the embedded default scene
};

struct DefaultSceneArgs {
  bool all = false;  // --all: every key of a scene file, with its unit and default (scene_template.h)
};

void add_run_options(CLI::App& cmd, RunArgs& args);
int run_command(const RunArgs& args);
void add_check_options(CLI::App& cmd, CheckArgs& args);
int check_command(const CheckArgs& args);
void add_default_scene_options(CLI::App& cmd, DefaultSceneArgs& args);
int default_scene_command(const DefaultSceneArgs& args);

}  // namespace sg::app
