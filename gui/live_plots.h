// The live plots' curves from Simulation::timeseries(), as floats for ImGui::PlotLines. No OpenGL here.
#pragma once

#include <vector>

#include "core/sim/simulation.h"

namespace sg::gui {

struct LivePlots {
  std::vector<float> time;              // s, one per row
  std::vector<float> grains_in_hopper;
  std::vector<float> discharged_mass;   // kg, cumulative
  std::vector<float> flow_rate;         // kg/s: Δ discharged mass / Δ t between rows (0 for the first)
  std::vector<float> kinetic_energy;    // J, translational + rotational
};

// The last `max_rows` rows (all when 0).
LivePlots live_plots(const std::vector<TimeSeriesRow>& rows, std::size_t max_rows = 0);

}  // namespace sg::gui
