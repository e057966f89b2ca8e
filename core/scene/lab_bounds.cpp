#include "core/scene/lab_bounds.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace sg {

namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// The line of doc[table][key] (of doc[table][index][key] with index ≥ 0), or 0.
int line_of(const toml::table& doc, const std::string& table, const std::string& key, int index = -1) {
  const toml::node* t = doc.get(table);
  if (t && index >= 0 && t->as_array() && index < static_cast<int>(t->as_array()->size()))
    t = t->as_array()->get(static_cast<std::size_t>(index));
  const toml::table* tt = t ? t->as_table() : nullptr;
  const toml::node* n = tt ? tt->get(key) : nullptr;
  return n ? line_of_node(*n) : tt ? line_of_node(*tt) : 0;
}

struct Checker {
  const toml::table& doc;
  Diagnostics& diag;

  // A length `value` (m) given as table.key: a warning when it lies outside [lo, hi].
  void length(const std::string& table, const std::string& key, double value, double lo, double hi,
              const std::string& what, int index = -1) {
    if (value >= lo && value <= hi) return;
    const std::string bounds = lo > 0 ? "outside " + number(lo) + " … " + number(hi) + " m"
                                      : "above " + number(hi) + " m";
    const std::string name = index >= 0 ? table + "[" + std::to_string(index) + "]." + key : table + "." + key;
    diag.warning(line_of(doc, table, key, index), name,
                 number(value) + " m is " + bounds + ", " + what + "; lengths are in metres" +
                     (value > hi ? " (" + number(value) + " mm is " + number(value * 1e-3) + " m)" : ""));
  }

  void speed(const std::string& table, const std::string& key, double value, const std::string& what, int index = -1) {
    if (!(value > kMaxLabSpeed)) return;
    const std::string name = index >= 0 ? table + "[" + std::to_string(index) + "]." + key : table + "." + key;
    diag.warning(line_of(doc, table, key, index), name,
                 number(value) + " m/s is above " + number(kMaxLabSpeed) + " m/s, " + what +
                     "; speeds are in m/s and lengths in metres");
  }
};

}  // namespace

void warn_outside_lab_bounds(const toml::table& doc, const Scene& s, Diagnostics& diag) {
  Checker c{doc, diag};
  const std::string grains = "the grains of any laboratory hopper";
  const std::string vessel = "the size of any laboratory or industrial hopper or silo";
  if (s.hopper) {
    const HopperSpec& h = *s.hopper;
    const SizeDistribution& d = h.sizes;
    if (d.kind == SizeDistribution::Kind::Monodisperse)
      c.length("grains", "diameter", d.diameter, kMinLabDiameter, kMaxLabDiameter, grains);
    else {
      c.length("grains", "min_diameter", d.min_diameter, kMinLabDiameter, kMaxLabDiameter, grains);
      c.length("grains", "max_diameter", d.max_diameter, kMinLabDiameter, kMaxLabDiameter, grains);
    }
    const bool silo = h.shape == HopperSpec::Shape::Cylinder;
    const std::string t = silo ? "silo" : "hopper";
    c.length(t, silo ? "diameter" : "width", h.width, 0, kMaxLabLength, vessel);
    if (!silo) c.length(t, "thickness", h.thickness, 0, kMaxLabLength, vessel);
    c.length(t, "height", h.height, 0, kMaxLabLength, vessel);
  }
  // Particles: the first grain outside the bounds stands for the others (a file of 10^4 grains in
  // millimetres gets one warning per key, not 10^4).
  bool radius_warned = false, speed_warned = false;
  for (std::size_t i = 0; i < s.grains.size() && !s.hopper; ++i) {
    const ExplicitGrain& g = s.grains[i];
    const int k = static_cast<int>(i);
    const double d = 2.0 * g.radius, v = std::sqrt(glm::dot(g.velocity, g.velocity));
    if (!radius_warned && !(d >= kMinLabDiameter && d <= kMaxLabDiameter)) {
      c.length("particles", "radius", g.radius, 0.5 * kMinLabDiameter, 0.5 * kMaxLabDiameter,
               "the radius of the grains of any laboratory hopper", k);
      radius_warned = true;
    }
    if (!speed_warned && v > kMaxLabSpeed) {
      c.speed("particles", "velocity", v, "faster than grains in any hopper", k);
      speed_warned = true;
    }
  }
  c.speed("time", "expected_impact_speed", s.expected_impact_speed, "faster than grains meet in any hopper");
}

}  // namespace sg
