#include "core/scene/stability_section.h"

namespace sg {

void read_stability_section(TomlReader& top, Scene& s) {
  const toml::table* t = top.table("stability");
  if (!t) return;
  TomlReader r(*t, "stability", top.diagnostics());
  StabilitySpec& st = s.stability;
  st.enabled = r.boolean("enabled", st.enabled);
  st.check_every = r.number("check_every", st.check_every, "s");
  r.require(st.check_every > 0, "check_every", "must be > 0 s (set enabled = false to switch the checks off)");
  st.max_overlap = r.number("max_overlap", st.max_overlap, "fraction of the radius");
  r.require(st.max_overlap > 0 && st.max_overlap <= 1, "max_overlap", "must be in (0, 1] radii");
  st.domain_margin = r.number("domain_margin", st.domain_margin, "largest grain diameters");
  r.require(st.domain_margin >= 0, "domain_margin", "must be ≥ 0 diameters");
  st.speed_factor = r.number("speed_factor", st.speed_factor, "dimensionless");
  r.require(st.speed_factor >= 1, "speed_factor", "must be ≥ 1 (the fastest fall itself is allowed)");
  st.energy_tolerance = r.number("energy_tolerance", st.energy_tolerance, "dimensionless");
  r.require(st.energy_tolerance > 0, "energy_tolerance", "must be > 0 (a fraction of the energy budget)");
  r.finish();
}

}  // namespace sg
