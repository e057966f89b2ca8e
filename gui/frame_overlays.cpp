#include "gui/frame_overlays.h"

#include <algorithm>
#include <cmath>

#include "core/io/text.h"

namespace sg::gui {

std::string field_title(FieldKind kind) {
  switch (kind) {
    case FieldKind::FreeFall: return "free-fall fraction";
    case FieldKind::Contacts: return "contacts per grain";
    case FieldKind::VerticalVelocity: return "v_z, m/s";
    case FieldKind::HorizontalVelocity: return "v_x, m/s";
  }
  return "?";
}

std::vector<std::uint8_t> bed_cells(const Grid2D& contacts) {
  std::vector<std::uint8_t> shown(std::size_t(contacts.nx) * contacts.nz, 0);
  for (int i = 0; i < contacts.nx; ++i) {
    int top = -2;  // the column's highest cell of the bed
    for (int k = 0; k < contacts.nz; ++k)
      if (contacts.is_valid(i, k) && contacts.at(i, k) >= kBedContacts) top = k;
    for (int k = 0; k <= std::min(top + 1, contacts.nz - 1); ++k) shown[std::size_t(k) * contacts.nx + i] = 1;
  }
  return shown;
}

render::ColourRange field_range(FieldKind kind, const Scene& scene) {
  // Speeds on the scale of the grains' colours: √(2 |g| D0), rounded up.
  const double v =
      render::auto_range(std::sqrt(2 * glm::length(scene.gravity) * (scene.hopper ? scene.hopper->outlet_width : 0.01)))
          .max;
  switch (kind) {
    case FieldKind::FreeFall: return {0, 1};
    case FieldKind::Contacts: return {0, 6};
    case FieldKind::VerticalVelocity: return {-v, 0};
    case FieldKind::HorizontalVelocity: return {-0.5 * v, 0.5 * v};
  }
  return {0, 1};
}

render::FrameInfo frame_info_of(const Simulation& sim, const FrameOverlays& o) {
  render::FrameInfo f;
  f.time = double(sim.steps()) * sim.scene().dt;
  f.outlet_open = sim.outlet_open();
  const auto& series = sim.timeseries();
  if (!series.empty()) {
    f.grains_in_hopper = series.back().grains_in_hopper;
    // Current flow rate: discharged mass over the last window.
    std::size_t i = series.size() - 1;
    while (i > 0 && series[i].time > series.back().time - o.flow_window) --i;
    const double dt = series.back().time - series[i].time;
    if (dt > 0 && sim.outlet_open_time() >= 0)
      f.flow_rate = (series.back().discharged_mass - series[i].discharged_mass) / dt;
  }
  const FieldAccumulator* fields = sim.fields();
  const Scene& scene = sim.scene();
  f.arch_definition = o.arch_contact_number ? "contact-number" : "free-fall";
  if (o.arch && scene.hopper && scene.statistics.enabled && (!fields || fields->snapshots() == 0))
    f.arch_note = printf_string("%s arch: from %.3g s after opening", f.arch_definition.c_str(), scene.steady_after);
  if (!fields || fields->snapshots() == 0 || !scene.hopper) return f;
  StatisticsSpec spec = scene.statistics;
  if (o.arch_level >= 0) (o.arch_contact_number ? spec.contact_level : spec.level) = o.arch_level;
  if (o.arch) {
    const std::string wanted = o.arch_contact_number ? "contact_number" : "free_fall";
    for (const ArchResult& a :
         find_arches(*fields, spec, 0.5 * scene.hopper->outlet_width, glm::length(scene.gravity))) {
      if (a.definition == wanted && a.arch) f.arch = a.arch;
      if (a.arch)
        f.arches.push_back({a.definition == "free_fall"        ? "free-fall"
                            : a.definition == "contact_number" ? "contact-number"
                                                               : a.definition,
                            *a.arch});
    }
    if (!f.arch)
      f.arch_note = printf_string("%s arch: none yet (%zu samples)", f.arch_definition.c_str(), fields->snapshots());
  }
  if (o.heat_map) {
    int eps = 0;
    for (std::size_t k = 0; k < spec.epsilons.size(); ++k)
      if (spec.epsilons[k] == spec.epsilon) eps = int(k);
    f.heat_map = field_grid(*fields, o.heat_field, eps, spec.min_samples);
    f.heat_map_shown = bed_cells(field_grid(*fields, FieldKind::Contacts, eps, spec.min_samples));
    f.heat_map_title = field_title(o.heat_field);
    f.heat_map_range = field_range(o.heat_field, scene);
  }
  return f;
}

}  // namespace sg::gui
