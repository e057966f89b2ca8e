// `sandglass default-scene --all`: the default hopper scene with every other key of a scene file
// written at its default, each key under a comment giving its unit, default and allowed values, from
// the key tables of docs/scenes.md (scene_reference.h). It loads as it stands and gives the scene the
// default one gives: the keys it sets beyond the default scene's are at the loader's defaults. Keys
// without a default (another scene type's, another variant's, a required key of a table the default
// scene has not) and keys whose default is derived from others are written commented out.
#pragma once

#include <string>

namespace sg {

// The template from docs/scenes.md's text and the default scene's TOML text. Throws
// std::invalid_argument when the default scene is not valid TOML.
std::string scene_template(const std::string& reference_markdown, const std::string& default_scene);

// The template of this build: its embedded docs/scenes.md and default scene.
std::string scene_template();

}  // namespace sg
