#include "gui/scene_edits.h"

#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

#include "core/scene/embedded_scene.h"
#include "core/io/atomic_file.h"
#include "core/scene/time_step.h"

namespace sg::gui {

namespace {

// The [[materials]] entry the grains are made of (by grains.material's name), or null.
toml::table* grain_material_table(toml::table& doc) {
  const auto name = doc["grains"]["material"].value<std::string>();
  toml::array* materials = doc["materials"].as_array();
  if (!name || !materials) return nullptr;
  for (toml::node& m : *materials)
    if (toml::table* t = m.as_table(); t && (*t)["name"].value<std::string>() == *name) return t;
  return nullptr;
}

toml::table parse(const SceneSource& source) {
  try {
    return toml::parse(source.text, source.name);
  } catch (const toml::parse_error& e) {
    throw SceneError({source.name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description())});
  }
}

}  // namespace

SceneSource read_scene_source(const std::string& path) {
  if (path.empty()) return {embedded_default_scene(), "<embedded>"};
  std::string text;
  if (!read_whole_file(path, text)) throw std::runtime_error(path + ": cannot read the scene file");
  return {text, path};
}

SceneEdits current_edits(const SceneSource& source, const Scene& scene) {
  if (!scene.hopper) throw std::invalid_argument(source.name + ": the scene panel edits hopper and silo scenes only");
  SceneEdits e;
  const HopperSpec& h = *scene.hopper;
  e.outlet_width = h.outlet_width;
  e.friction = scene.pair_mu(h.grain_material, h.grain_material);
  e.restitution = scene.pair_e(h.grain_material, h.grain_material);
  e.grain_count = h.grain_count;
  toml::table doc = parse(source);
  // dt_fraction as written, or the absolute dt expressed as one (the time-step report knows T_R).
  e.dt_fraction = doc["time"]["dt_fraction"].value<double>().value_or(0.0);
  if (e.dt_fraction <= 0) e.dt_fraction = compute_time_step(scene).dt_over_rayleigh;
  return e;
}

SceneSource apply_edits(const SceneSource& source, const SceneEdits& e) {
  toml::table doc = parse(source);
  const bool silo = doc["scene"]["type"].value<std::string>() == "silo";
  const std::string section = silo ? "silo" : "hopper";
  if (toml::table* h = doc[section].as_table()) h->insert_or_assign(silo ? "outlet_diameter" : "outlet_width", e.outlet_width);
  if (toml::table* g = doc["grains"].as_table()) g->insert_or_assign("count", e.grain_count);
  if (toml::table* m = grain_material_table(doc)) {
    m->insert_or_assign("friction", e.friction);
    m->insert_or_assign("restitution", e.restitution);
  }
  if (!doc["time"].as_table()) doc.insert("time", toml::table{});
  toml::table& time = *doc["time"].as_table();
  time.erase("dt");
  time.insert_or_assign("dt_fraction", e.dt_fraction);
  std::ostringstream text;
  text << doc << "\n";
  const std::string prefix = "scene panel (";
  const std::string name = source.name.rfind(prefix, 0) == 0 ? source.name : prefix + source.name + ")";
  return {text.str(), name};
}

LoadedScene load_edited_scene(const SceneSource& source, const SceneEdits& edits) {
  const SceneSource edited = apply_edits(source, edits);
  return load_scene_string(edited.text, edited.name);
}

}  // namespace sg::gui
