// The `sandglass` sub-commands.
#pragma once

#include <optional>
#include <string>

namespace sg::app {

struct RunArgs {
  std::string scene;             // path; empty = the embedded default scene
  std::string backend = "auto";  // cpu | cuda | auto
  std::string out;               // output folder; empty = sandglass-output/<scene name>
  std::optional<double> time;    // override of time.end_time, s
  int threads = 0;               // CPU threads; 0 = all cores
  bool snapshots = true;
  std::string precision;         // CUDA: float | double ("" = float)
};

int run_command(const RunArgs& args);
int check_command(const std::string& scene);
int print_default_scene();

}  // namespace sg::app
