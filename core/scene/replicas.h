// Replicas: independent copies of a hopper or silo scene run together in one backend (docs/scenes.md,
// [replicas]). Each replica has its own seed (its own fill and recycling draws) and may have its own
// outlet width and grain count; everything else is the scene's.
#pragma once

#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/toml_reader.h"

namespace sg {

// Read [replicas] into s.replicas: count, seeds, outlet_width (outlet_diameter for a silo) and
// grain_count, each list one entry per replica. Hopper and silo scenes only.
void read_replicas_section(TomlReader& top, Scene& s);

// `sandglass run --replicas N`: N replicas of the scene (the scene's lists must have N entries, or none).
// Throws std::runtime_error naming the flag and what to change.
void set_replica_count(Scene& s, int count);

// The replicas' scenes: replica r filled again with its seed (default scene.seed + r) at its grain
// count, with its outlet width; each is a scene of its own (no [replicas]). A scene without [replicas]
// gives itself alone. Throws SceneError naming the file, the key and each replica whose fill does not
// fit below the hopper's top.
std::vector<Scene> replica_scenes(const Scene& scene);

// For the commands that run a scene alone (sweep, accuracy, gui): the warning that its [replicas]
// table is not used ("" when it has none).
std::string replicas_ignored(const Scene& scene, const std::string& command);

// The seed of replica r.
std::uint64_t replica_seed(const Scene& scene, int r);

}  // namespace sg
