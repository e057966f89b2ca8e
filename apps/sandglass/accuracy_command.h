// `sandglass accuracy`: run time against error. Sweeps dt / T_R, precision (CUDA) and the neighbour
// skin over (a) the Chung & Ooi impact benchmarks, against their analytical values, and (b) a hopper
// discharge, against a converged reference run at small dt in double; writes accuracy.csv with the
// Pareto front marked, prints the table and plots error against wall time (tools/plot_accuracy.py).
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace sg::app {

struct AccuracyArgs {
  std::string backend = "auto";  // cpu | cuda | auto
  std::string precisions;        // comma list of float, double; "" = double (CPU) or float,double (CUDA)
  std::string dt_fractions = "0.02,0.05,0.1,0.2,0.3,0.5";  // dt / T_R
  std::string skins = "0.15,0.3,0.6";                      // hopper neighbour skins, largest grain diameters
  std::string rebuild_triggers = "0.5";  // hopper rebuild triggers, fractions of the skin (physics.rebuild_trigger)
  double reference_dt = 0.02;            // dt / T_R of the hopper's reference run (in double)
  double reference_skin = 0.3;           // its skin, largest diameters
  int reference_seeds = 1;               // reference runs with seeds seed, seed + 1, …: their mean is the
                                         // reference and their spread the scatter of one trajectory
  std::string reference_from;            // reference.json of an earlier sweep of the same configuration ("" = run it)
  std::string cases = "impact,hopper";
  std::string scene;        // hopper or silo scene; empty = the embedded default hopper
  int grains = 0;           // --grains: grains poured into the hopper (0: the scene's)
  double hopper_time = 0;   // --hopper-time: simulated time of each hopper run, s (0: the scene's)
  double settle_time = -1;  // --settle-time, s (< 0: the scene's)
  int threads = 0;          // CPU threads (0: all cores)
  std::string out;          // default sandglass-output/accuracy
  bool plot = true;         // run tools/plot_accuracy.py when python3 and matplotlib are there
};

void add_accuracy_options(CLI::App& cmd, AccuracyArgs& args);
int accuracy_command(const AccuracyArgs& args);

}  // namespace sg::app
