// The scene a snapshot carries (core/sim/snapshot_scene.h): written into its FieldData and read back as
// the run had it, absent from an older snapshot, refused where it is damaged.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/scene/hopper_builder.h"
#include "core/sim/snapshot_scene.h"

namespace sg {
namespace {

Scene hopper_scene() {
  Scene s;
  s.name = "small_hopper";
  s.type = Scene::Type::Hopper;
  HopperSpec h;
  h.width = 0.08, h.thickness = 0.012, h.height = 0.2, h.outlet_width = 0.024, h.removal_depth = 0.01;
  h.settle_time = 0.15;
  h.sizes.kind = SizeDistribution::Kind::Uniform, h.sizes.min_diameter = 0.003, h.sizes.max_diameter = 0.005;
  s.hopper = h;
  s.outlet_wall = build_hopper_walls(h, s.walls);
  s.gravity = {0.5, 0, -9.8};
  s.statistics.epsilon = 0.05, s.statistics.min_samples = 7;
  return s;
}

TEST(SnapshotScene, WhatARunWritesReadsBackAsTheRunHadIt) {
  const Scene scene = hopper_scene();
  SnapshotExtras extras;
  add_snapshot_scene(snapshot_scene(scene, true, std::pair{0.0, 1.5}), extras);
  const std::optional<SnapshotScene> back = snapshot_scene_from(extras, "snap.vtu");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->name, "small_hopper");
  EXPECT_EQ(back->gravity, scene.gravity);
  ASSERT_EQ(back->walls.size(), scene.walls.size());
  EXPECT_TRUE(same_walls(back->walls, scene.walls));
  EXPECT_EQ(back->outlet_wall, scene.outlet_wall);
  EXPECT_TRUE(back->walls[back->outlet_wall].slot_open);  // the outlet as it stood, not as the scene starts
  ASSERT_TRUE(back->hopper.has_value());
  EXPECT_EQ(back->hopper->outlet_width, 0.024);
  EXPECT_EQ(back->hopper->sizes.largest(), 0.005);
  EXPECT_EQ(back->hopper->settle_time, 0.15);
  EXPECT_EQ(back->free_fall_epsilon, 0.05);
  EXPECT_EQ(back->min_samples, 7);
  ASSERT_TRUE(back->frame_speed_range.has_value());
  EXPECT_EQ(back->frame_speed_range->second, 1.5);
  const Scene again = scene_of(*back);
  EXPECT_TRUE(again.hopper && again.type == Scene::Type::Hopper && !again.silo);
  EXPECT_EQ(again.statistics.epsilon, 0.05);

  SnapshotExtras closed;
  add_snapshot_scene(snapshot_scene(scene, false), closed);
  const SnapshotScene c = *snapshot_scene_from(closed, "snap.vtu");
  EXPECT_FALSE(c.walls[c.outlet_wall].slot_open);
  EXPECT_FALSE(c.frame_speed_range.has_value());  // the frames' automatic range: none recorded
}

TEST(SnapshotScene, AnOlderSnapshotCarriesNoneAndADamagedOneIsRefused) {
  EXPECT_FALSE(snapshot_scene_from(SnapshotExtras{}, "old.vtu").has_value());
  SnapshotExtras full;
  add_snapshot_scene(snapshot_scene(hopper_scene(), false), full);
  for (const char* dropped : {"Gravity", "Statistics", "OutletWall", "SceneName"}) {
    SnapshotExtras e = full;
    e.field_data.erase(std::remove_if(e.field_data.begin(), e.field_data.end(),
                                      [&](const VtuFieldArray& f) { return f.name == dropped; }),
                       e.field_data.end());
    try {
      snapshot_scene_from(e, "cut.vtu");
      ADD_FAILURE() << "no " << dropped << " was accepted";
    } catch (const std::runtime_error& err) {
      EXPECT_NE(std::string(err.what()).find("'cut.vtu'"), std::string::npos) << err.what();
    }
  }
  SnapshotExtras ragged = full;
  for (VtuFieldArray& f : ragged.field_data)
    if (f.name == "Walls") f.components = 17;
  EXPECT_THROW(snapshot_scene_from(ragged, "ragged.vtu"), std::runtime_error);
}

TEST(SnapshotScene, WallsDifferWhenTheGeometryDoes) {
  const Scene a = hopper_scene();
  Scene wider = hopper_scene();
  wider.hopper->outlet_width = 0.03;
  wider.walls.clear();
  build_hopper_walls(*wider.hopper, wider.walls);
  EXPECT_TRUE(same_walls(a.walls, a.walls));
  EXPECT_FALSE(same_walls(a.walls, wider.walls));
  Scene silo;
  HopperSpec h;
  h.shape = HopperSpec::Shape::Cylinder, h.width = 0.08, h.height = 0.2, h.outlet_width = 0.024;
  build_silo_walls(h, silo.walls);
  EXPECT_FALSE(same_walls(a.walls, silo.walls));
  std::vector<Wall<double>> open = a.walls;
  open[a.outlet_wall].slot_open = true;  // the outlet's state is not the geometry
  EXPECT_TRUE(same_walls(a.walls, open));
}

}  // namespace
}  // namespace sg
