// Reads a scene file (TOML) into a Scene, validating every key. docs/scenes.md documents the format.
#pragma once

#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

struct LoadedScene {
  Scene scene;
  std::vector<std::string> warnings;  // "file:line: key: message"
};

// Throw SceneError listing every problem found ("file:line: key: what; allowed").
LoadedScene load_scene_file(const std::string& path);
LoadedScene load_scene_string(const std::string& text, const std::string& source_name);

}  // namespace sg
