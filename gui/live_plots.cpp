#include "gui/live_plots.h"

namespace sg::gui {

LivePlots live_plots(const std::vector<TimeSeriesRow>& rows, std::size_t max_rows) {
  LivePlots p;
  const std::size_t first = max_rows && rows.size() > max_rows ? rows.size() - max_rows : 0;
  for (std::size_t i = first; i < rows.size(); ++i) {
    const TimeSeriesRow& r = rows[i];
    p.time.push_back(float(r.time));
    p.grains_in_hopper.push_back(float(r.grains_in_hopper));
    p.discharged_mass.push_back(float(r.discharged_mass));
    const double dt = i > 0 ? r.time - rows[i - 1].time : 0.0;
    p.flow_rate.push_back(dt > 0 ? float((r.discharged_mass - rows[i - 1].discharged_mass) / dt) : 0.0f);
    p.kinetic_energy.push_back(float(r.kinetic_translational + r.kinetic_rotational));
  }
  return p;
}

}  // namespace sg::gui
