// `sandglass sweep SCENE --outlet 4d,6d,...`: one run per outlet width, then the Beverloo fit.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace sg::app {

struct SweepArgs {
  std::string scene;    // hopper or silo scene; empty = the embedded default
  std::string outlets;  // comma list: "4d,6d" (grain diameters) or "0.016,0.024" (m)
  std::string backend = "auto";
  std::string precision;
  std::string out;  // default sandglass-output/<scene>-sweep
  int threads = 0;
  double time = 0;  // override of end_time, s (0: the scene's)
};

void add_sweep_options(CLI::App& cmd, SweepArgs& args);
int sweep_command(const SweepArgs& a);

}  // namespace sg::app
