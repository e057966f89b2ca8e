// The [stability] section of a scene file (docs/scenes.md): Scene::stability.
#pragma once

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

// Read [stability] into s.stability; absent keys keep their defaults.
void read_stability_section(TomlReader& top, Scene& s);

}  // namespace sg
