// `sandglass sweep SCENE --outlet 4d,6d,...`: one run per outlet width, then the Beverloo fit.
// Checkpoints, SIGINT/SIGTERM/SIGHUP and --resume as for a run (study_checkpoints.h, interrupts.h): the
// checkpoint holds the outlet running and the results of the outlets before it.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace sg::app {

struct SweepArgs {
  std::string scene;    // hopper or silo scene; empty = the embedded default
  std::string outlets;  // comma list: "4d,6d" (grain diameters) or "0.016,0.024" (m)
  std::string backend = "auto";
  std::string precision;
  std::string out;  // default sandglass-output/<scene>-sweep
  int threads = 0;
  double time = 0;                 // override of end_time, s (0: the scene's)
  bool overwrite = false;          // clear an earlier command's outputs in --out first
  std::string resume;              // continue the sweep in this folder from its checkpoint
  std::string checkpoint_every;    // override of output.checkpoint_every ("" = the scene's)
  std::vector<std::string> given;  // the flags given on the command line (checked by --resume)
};

void add_sweep_options(CLI::App& cmd, SweepArgs& args);
int sweep_command(const SweepArgs& a);

}  // namespace sg::app
