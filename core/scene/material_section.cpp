#include "core/scene/material_section.h"

#include <cstdio>
#include <utility>
#include <vector>

namespace sg {

namespace {

// A rigid (wall) material without restitution (or friction) takes 0.5, which is then averaged into
// every pair it is in: a silent choice that changes results (a grain with e = 0.98 meeting such a wall
// rebounds with e = 0.74). Say so for each pair with a grain material that no [[material_pairs]] entry
// sets.
void warn_of_defaulted_pairs(TomlReader& top, const Scene& s, const std::vector<std::pair<std::size_t, int>>& defaulted,
                             const std::vector<char>& given, const char* key, const char* symbol,
                             const std::vector<double>& pair_value) {
  const std::size_t n = s.materials.size();
  for (const auto& [m, line] : defaulted) {
    std::string pairs;
    for (std::size_t k = 0; k < n; ++k) {
      if ((s.materials[m].rigid && s.materials[k].rigid) || given[m * n + k]) continue;
      char v[32];
      std::snprintf(v, sizeof v, "%.3g", pair_value[m * n + k]);
      pairs += (pairs.empty() ? "" : ", ") + s.materials[m].name + "–" + s.materials[k].name + " " + symbol + " = " + v;
    }
    if (pairs.empty()) continue;
    top.diagnostics().warning(line, "materials[" + std::to_string(m) + "]." + key,
                              std::string("not given: 0.5 is assumed and averaged into its pairs (") + pairs +
                                  "); give " + key + ", or set each pair in [[material_pairs]]");
  }
}

}  // namespace

void read_materials(TomlReader& top, Scene& s, MaterialIndex& index) {
  std::vector<std::pair<std::size_t, int>> defaulted_e, defaulted_mu;  // (material, line) without e / μ
  const auto tables = top.table_array("materials");
  if (tables.empty()) top.require(false, "materials", "missing; at least one [[materials]] entry is required");
  for (std::size_t i = 0; i < tables.size(); ++i) {
    TomlReader r(*tables[i], "materials[" + std::to_string(i) + "]", top.diagnostics());
    Material m;
    m.name = r.string("name", "");
    r.require(!m.name.empty(), "name", "missing or empty; every material needs a unique name");
    if (index.by_name.count(m.name))
      r.require(false, "name",
                "material \"" + m.name + "\" is defined twice (first as materials[" +
                    std::to_string(index.by_name[m.name]) + "]); names must be unique");
    m.rigid = r.boolean("rigid", false);
    if (m.rigid) {
      r.require(!r.has("youngs_modulus") && !r.has("poisson_ratio"), "rigid",
                "a rigid material has no youngs_modulus/poisson_ratio; remove them or set rigid = false");
    } else {
      m.youngs_modulus = r.required_number("youngs_modulus", "Pa");
      r.require(m.youngs_modulus > 0, "youngs_modulus", "must be > 0 Pa");
      m.poisson_ratio = r.required_number("poisson_ratio", "dimensionless");
      r.require(m.poisson_ratio > -1 && m.poisson_ratio < 0.5, "poisson_ratio", "must be in (−1, 0.5)");
    }
    m.density = r.number("density", 0.0, "kg/m³");
    r.require(m.density >= 0, "density", "must be ≥ 0 kg/m³ (grain materials need > 0)");
    if (m.rigid && !r.has("restitution")) defaulted_e.push_back({i, r.table_line()});
    if (m.rigid && !r.has("friction")) defaulted_mu.push_back({i, r.table_line()});
    m.restitution = r.number("restitution", m.restitution, "dimensionless");
    r.require(m.restitution > 0 && m.restitution <= 1, "restitution", "must be in (0, 1]");
    m.friction = r.number("friction", m.friction, "dimensionless");
    r.require(m.friction >= 0, "friction", "must be ≥ 0");
    r.finish();
    index.by_name[m.name] = static_cast<int>(s.materials.size());
    s.materials.push_back(m);
  }
  // Default pair values: the arithmetic mean of the two materials' e and μ.
  const std::size_t n = s.materials.size();
  s.pair_restitution.assign(n * n, 0.0);
  s.pair_friction.assign(n * n, 0.0);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      s.pair_restitution[a * n + b] = 0.5 * (s.materials[a].restitution + s.materials[b].restitution);
      s.pair_friction[a * n + b] = 0.5 * (s.materials[a].friction + s.materials[b].friction);
    }
  std::vector<char> given_e(n * n, 0), given_mu(n * n, 0);  // pairs set by [[material_pairs]]
  const auto pairs = top.table_array("material_pairs");
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    TomlReader r(*pairs[i], "material_pairs[" + std::to_string(i) + "]", top.diagnostics());
    const int a = index.lookup(r, "a", true, "");
    const int b = index.lookup(r, "b", true, "");
    // With no materials at all there is no pair table to write into (the error is already reported).
    if (auto e = r.optional_number("restitution", "dimensionless")) {
      r.require(*e > 0 && *e <= 1, "restitution", "must be in (0, 1]");
      if (n > 0)
        s.pair_restitution[a * n + b] = s.pair_restitution[b * n + a] = *e, given_e[a * n + b] = given_e[b * n + a] = 1;
    }
    if (auto mu = r.optional_number("friction", "dimensionless")) {
      r.require(*mu >= 0, "friction", "must be ≥ 0");
      if (n > 0)
        s.pair_friction[a * n + b] = s.pair_friction[b * n + a] = *mu, given_mu[a * n + b] = given_mu[b * n + a] = 1;
    }
    r.finish();
  }
  warn_of_defaulted_pairs(top, s, defaulted_e, given_e, "restitution", "e", s.pair_restitution);
  warn_of_defaulted_pairs(top, s, defaulted_mu, given_mu, "friction", "μ", s.pair_friction);
}

}  // namespace sg
