// The scene panel's parameters. Edits are written into the scene's TOML text and the text is loaded
// again by the scene loader, so that a value the loader refuses is refused here with the very message
// a scene file with that value gets ("<source>:line: key: what is allowed"). No OpenGL here.
#pragma once

#include <string>

#include "core/scene/scene_loader.h"

namespace sg::gui {

// The scene's TOML text and the name its messages carry.
struct SceneSource {
  std::string text;
  std::string name;  // the file path, or "<embedded>"
};

// The default scene when `path` is empty, else the file (std::runtime_error naming it if unreadable).
SceneSource read_scene_source(const std::string& path);

// What the scene panel edits; every field is a scene-file key.
struct SceneEdits {
  double outlet_width = 0;  // m: hopper.outlet_width (silo.outlet_diameter)
  double friction = 0;      // grain–grain μ: materials[grains.material].friction
  double restitution = 0;   // grain–grain e: materials[grains.material].restitution
  double dt_fraction = 0;   // time.dt_fraction, of the Rayleigh time (replaces time.dt if the scene gave it)
  long long grain_count = 0;  // grains.count
};

// The values of a hopper or silo scene (the loaded `scene` supplies what the text leaves to defaults,
// e.g. dt_fraction of a scene that gives dt). Throws std::invalid_argument for other scene types.
SceneEdits current_edits(const SceneSource& source, const Scene& scene);

// The source with the edits written in (re-serialised by toml++: comments are dropped). The name
// becomes "scene panel (NAME)". The text is not checked here: load it.
SceneSource apply_edits(const SceneSource& source, const SceneEdits& edits);

// apply_edits + load_scene_string: the scene, or sg::SceneError with the loader's messages.
LoadedScene load_edited_scene(const SceneSource& source, const SceneEdits& edits);

}  // namespace sg::gui
