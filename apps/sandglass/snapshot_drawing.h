// What `sandglass render` draws a snapshot with: the scene the snapshot carries (the walls as they stood,
// the run's colour range, its grains' free-fall flags: core/sim/snapshot_scene.h), or the one --scene
// names, checked against the snapshot so that a silo is never drawn around a hopper's grains. A snapshot
// of an older sandglass carries none of it: it is drawn with what there is, and the warnings say what
// is missing.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/io/vtu_writer.h"
#include "core/scene/scene.h"
#include "render/colour_map.h"

namespace sg::app {

struct SnapshotDrawing {
  Scene scene;                                     // frames the snapshot; without walls if none is known
  bool has_scene = false;                          // the snapshot's or --scene's (else the grains alone)
  std::optional<bool> outlet_open;                 // the outlet at the snapshot's time, if it says
  std::optional<render::ColourRange> speed_range;  // the run's frames' --speed-range, m/s
  std::vector<std::string> warnings;               // what the picture lacks, and why
};

// Throws std::runtime_error when `scene_path` (may be empty) does not fit the snapshot: other walls than
// the snapshot's own, or, for a snapshot that carries no scene, grains outside its walls.
SnapshotDrawing snapshot_drawing(const std::string& snapshot_path, const std::string& scene_path,
                                 const ParticleState& grains, const SnapshotExtras& extras);

// "a quasi-2D hopper \"small_hopper\" 0.08 m wide, outlet 0.024 m": what a scene is, for messages.
std::string describe_scene(const Scene& scene);

}  // namespace sg::app
