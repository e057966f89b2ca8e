// The key tables of docs/scenes.md, the scene file reference, read as data: every key the reference
// lists, per table of a scene file, with its type, unit, default and allowed values as written there.
// The same rows give `sandglass default-scene --all` (scene_template.h) and are checked against the
// scene loader by the tests (tests/core/scene/test_scene_template.cpp, test_scene_keys_documented.cpp).
#pragma once

#include <string>
#include <vector>

namespace sg {

struct DocumentedKey {
  std::string section;   // the scene file's table: "hopper", "materials" (for [[materials]]), …
  bool array = false;    // an array of tables ([[materials]])
  std::string key;       // the key as written in a scene file
  std::string type;      // "number", "string", … ("" in a table of keys by variant)
  std::string unit;      // "s", "m/s²", … ("—" when dimensionless)
  std::string fallback;  // the default cell with its backticks removed ("required", "0.3", …)
  bool literal = false;  // the default cell is one TOML value in backticks (`0.3`, `"cubic"`, `[0, 0, 0]`)
  std::string allowed;   // the allowed cell, backticks removed; in a table of keys by variant, "variant: allowed"
};

// The rows of docs/scenes.md's "## [name]" and "## [[name]]" sections, in the order written: each
// row of a table with a "key" column, and each key named in a "keys" column (a key cell that names
// two keys, `a` (`b` for …), gives a row for each).
std::vector<DocumentedKey> documented_scene_keys(const std::string& markdown);

// docs/scenes.md as compiled into the binary.
const char* embedded_scene_reference();

}  // namespace sg
