// What a picture of a snapshot needs of the run's scene, carried in the snapshot's FieldData
// (SnapshotExtras, core/io/vtu_writer.h) so that `sandglass render SNAPSHOT.vtu` draws it as the run's
// frames did: the walls as they stood at the snapshot's time (the outlet open or closed), gravity, the
// hopper's or silo's frame, the statistics' ε and sample threshold, and the colour range the run's
// frames were given (--speed-range), if any. FieldData arrays, each Float64 unless said:
//   SceneName (UInt8 text); Gravity (3, m/s²); Walls (18 a wall: kind, origin 3, normal 3, axis_u 3,
//   axis_v 3, half_u, half_v, slot_half_width, slot_open, material; m); OutletWall (1: index, −1 none);
//   Hopper (8: shape 0 quasi-2D / 1 cylinder, width, thickness, height, outlet_width, removal_depth,
//   largest grain diameter, settle_time; m, s; hoppers and silos only); Statistics (2: ε, min_samples);
//   FrameSpeedRange (2, m/s; only where the run's frames had --speed-range).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "core/io/vtu_writer.h"
#include "core/scene/scene.h"

namespace sg {

struct SnapshotScene {
  std::string name;
  Vec3d gravity{0, 0, -9.81};       // m/s²
  std::vector<Wall<double>> walls;  // the outlet's slot_open as at the snapshot's time
  int outlet_wall = -1;             // index in `walls` of the wall with the outlet (−1: none)
  // Hoppers and silos: shape, width, thickness, height, outlet_width, removal_depth, settle_time and
  // (sizes, monodisperse) the largest grain diameter; the rest of the spec at its defaults.
  std::optional<HopperSpec> hopper;
  double free_fall_epsilon = 0.1, min_samples = 20;            // the statistics' ε and masking threshold
  std::optional<std::pair<double, double>> frame_speed_range;  // m/s: --speed-range of the run's frames
};

// The description of replica scene `scene` with its outlet open or not.
SnapshotScene snapshot_scene(const Scene& scene, bool outlet_open,
                             std::optional<std::pair<double, double>> frame_speed_range = std::nullopt);

// A Scene with what `s` carries and defaults elsewhere: for the renderer's framing (scene_geometry), the
// heat map's ranges and statistics. Its walls are the snapshot's, outlet included.
Scene scene_of(const SnapshotScene& s);

// Appends the arrays above to `extras.field_data`.
void add_snapshot_scene(const SnapshotScene& s, SnapshotExtras& extras);

// The scene that a snapshot's extras carry; none where they carry none (a snapshot written by an older
// sandglass). A partial or malformed description throws std::runtime_error naming `path` and the array.
std::optional<SnapshotScene> snapshot_scene_from(const SnapshotExtras& extras, const std::string& path);

// Whether the walls of two scenes are the same (kind, position, extent and slot to 1 µm; the slot's
// state and the walls' materials aside): the check that `render --scene` draws the snapshot's scene.
bool same_walls(const std::vector<Wall<double>>& a, const std::vector<Wall<double>>& b);

}  // namespace sg
