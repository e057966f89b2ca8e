// The commented template of every scene key (scene_template.h).
#include "core/scene/scene_template.h"

#include <set>
#include <sstream>
#include <stdexcept>

#include <toml++/toml.h>

#include "core/scene/embedded_scene.h"
#include "core/scene/scene_reference.h"

namespace sg {

namespace {

const char* const kHeader =
    "# Every key of a Sandglass scene file (docs/scenes.md), SI units. This is the default hopper\n"
    "# (`sandglass default-scene`) with every other key written at its default: it loads as it stands and\n"
    "# runs as the default scene does. Above each key: its type and unit, its default and what is allowed.\n"
    "# Keys written commented out (\"# key = …\") have no default here: another scene type's or variant's,\n"
    "# or a default derived from other keys.\n";

// The value of `n` as the default scene writes it, with its comment ("0.16   # L = 40 d"); a value over
// several lines is written again by toml++.
std::string source_text(const toml::node& n, const std::vector<std::string>& lines) {
  const toml::source_region& at = n.source();
  if (at.begin.line == at.end.line && at.begin.line >= 1 && at.begin.line <= lines.size()) {
    const std::string& line = lines[at.begin.line - 1];
    if (at.begin.column >= 1 && at.begin.column <= line.size()) {
      std::string text = line.substr(at.begin.column - 1);
      return text.substr(0, text.find_last_not_of(" \t\r") + 1);
    }
  }
  std::ostringstream out;
  n.visit([&out](const auto& v) { out << v; });
  return out.str();
}

// "# type, unit; default: …; allowed", wrapped at about 100 columns.
std::string comment(const DocumentedKey& k) {
  std::string c = k.type;
  if (!k.unit.empty() && k.unit != "—") c += (k.type.empty() ? "" : ", ") + k.unit;
  c += std::string(c.empty() ? "" : "; ") + "default: " + k.fallback;
  if (!k.allowed.empty()) c += "; " + k.allowed;
  std::string out, line = "#";
  std::istringstream words(c);
  for (std::string w; words >> w;) {
    if (line.size() + 1 + w.size() > 100 && line.size() > 1) out += line + "\n", line = "#";
    line += " " + w;
  }
  return out + line + "\n";
}

// The keys of one table: from `given` (the default scene's table, or null) where it has them, at
// their default where there is one, commented out otherwise; then any key of `given` the reference
// does not list, so that the template gives the same scene.
void write_keys(std::ostringstream& out, const std::vector<const DocumentedKey*>& keys, const toml::table* given,
                const std::vector<std::string>& lines) {
  std::set<std::string> written;
  for (const DocumentedKey* k : keys) {
    if (!written.insert(k->key).second) continue;
    out << comment(*k);
    const toml::node* v = given ? given->get(k->key) : nullptr;
    if (v) out << k->key << " = " << source_text(*v, lines) << "\n";
    else if (k->literal) out << k->key << " = " << k->fallback << "\n";
    else out << "# " << k->key << " = …\n";
  }
  if (given)
    for (const auto& [key, v] : *given)
      if (!written.count(std::string(key.str()))) out << key.str() << " = " << source_text(v, lines) << "\n";
}

// A table the default scene has not is written when every key of it has a default; otherwise only as
// comments.
void write_absent(std::ostringstream& out, const std::string& section, bool array,
                  const std::vector<const DocumentedKey*>& keys) {
  bool all_defaults = true;
  for (const DocumentedKey* k : keys) all_defaults = all_defaults && k->literal;
  const std::string head = array ? "[[" + section + "]]" : "[" + section + "]";
  if (all_defaults) {
    out << head << "\n";
    write_keys(out, keys, nullptr, {});
    return;
  }
  out << "# " << head << "  (not in this scene)\n";
  std::set<std::string> written;
  for (const DocumentedKey* k : keys) {
    if (!written.insert(k->key).second) continue;
    out << comment(*k);
    out << "# " << k->key << " = " << (k->literal ? k->fallback : "…") << "\n";
  }
}

}  // namespace

std::string scene_template(const std::string& reference_markdown, const std::string& default_scene) {
  toml::table scene;
  try {
    scene = toml::parse(default_scene, std::string("<default scene>"));
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument("the default scene is not valid TOML: " + std::string(e.description()));
  }
  std::vector<std::string> lines;
  std::istringstream text(default_scene);
  for (std::string line; std::getline(text, line);) lines.push_back(line);
  const std::vector<DocumentedKey> keys = documented_scene_keys(reference_markdown);
  std::vector<std::string> sections;  // in the reference's order
  for (const DocumentedKey& k : keys)
    if (sections.empty() || sections.back() != k.section) sections.push_back(k.section);

  std::ostringstream out;
  out << kHeader;
  for (const std::string& section : sections) {
    std::vector<const DocumentedKey*> of;
    bool array = false;
    for (const DocumentedKey& k : keys)
      if (k.section == section) of.push_back(&k), array = k.array;
    out << "\n";
    const toml::node* given = scene.get(section);
    if (!given) {
      write_absent(out, section, array, of);
    } else if (const toml::array* entries = given->as_array()) {
      for (std::size_t i = 0; i < entries->size(); ++i) {
        out << (i ? "\n" : "") << "[[" << section << "]]\n";
        write_keys(out, of, entries->get(i)->as_table(), lines);
      }
    } else {
      out << "[" << section << "]\n";
      write_keys(out, of, given->as_table(), lines);
    }
  }
  return out.str();
}

std::string scene_template() { return scene_template(embedded_scene_reference(), embedded_default_scene()); }

}  // namespace sg
