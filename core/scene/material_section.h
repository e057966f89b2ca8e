// The [[materials]] and [[material_pairs]] sections of a scene file (docs/scenes.md): Scene::materials
// and the pair tables, and the index by which other sections name a material.
#pragma once

#include <map>
#include <string>

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

// Materials by name, with the line where each was defined.
struct MaterialIndex {
  std::map<std::string, int> by_name;
  int lookup(TomlReader& r, const std::string& key, bool required, const std::string& fallback) {
    const std::string name = required && !r.has(key) ? std::string() : r.string(key, fallback);
    if (name.empty()) {
      r.require(false, key, "missing; the name of a [[materials]] entry is required");
      return 0;
    }
    auto it = by_name.find(name);
    if (it != by_name.end()) return it->second;
    std::string known;
    for (const auto& [n, i] : by_name) known += (known.empty() ? "\"" : ", \"") + n + "\"";
    r.require(false, key,
              "unknown material \"" + name + "\"; defined: " + (known.empty() ? std::string("none") : known));
    return 0;
  }
};

// Read [[materials]] and [[material_pairs]] into s (materials, pair_restitution, pair_friction) and
// `index`; a rigid material without restitution or friction warns for each pair that takes its 0.5.
void read_materials(TomlReader& top, Scene& s, MaterialIndex& index);

}  // namespace sg
