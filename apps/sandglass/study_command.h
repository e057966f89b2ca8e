// `sandglass study SCENE --outlet 4d,6d,... --seeds N`: every (outlet, seed) pair as a replica of one
// run, then per outlet the mean ± standard error over seeds of the flow rate, bulk density and arch
// heights, the statistical arch with its band, normalised profiles, the flux cross-check, and the fits
// over the outlets (core/study/, docs/study.md). Checkpoints, SIGINT/SIGTERM/SIGHUP and --resume as
// for a run (study_checkpoints.h, interrupts.h), in one process.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace sg::app {

struct StudyArgs {
  std::string scene;    // hopper or silo scene; empty = the embedded default
  std::string outlets;  // comma list: "4d,6d" (grain diameters) or "0.016,0.024" (m)
  int seeds = 8;        // seeds per outlet
  std::string first_seed = "1";
  std::optional<double> time;                    // override of time.end_time, s
  std::string profile_heights = "0,0.25,0.5,1";  // heights of the horizontal profiles, units of D0
  std::string backend = "auto";
  std::string precision;
  std::string out;                 // default sandglass-output/<scene>-study
  int threads = 0;                 // 0: all cores
  bool overwrite = false;          // clear an earlier command's outputs in --out first
  std::string resume;              // continue the study in this folder from its checkpoint
  std::string checkpoint_every;    // override of output.checkpoint_every ("" = the scene's)
  std::vector<std::string> given;  // the flags given on the command line (checked by --resume)
};

void add_study_options(CLI::App& cmd, StudyArgs& args);
int study_command(const StudyArgs& a);

}  // namespace sg::app
