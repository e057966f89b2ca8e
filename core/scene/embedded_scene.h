// The default demo scene (assets/scenes/hopper_default.toml), compiled into the binary.
#pragma once

namespace sg {
const char* embedded_default_scene();
}  // namespace sg
