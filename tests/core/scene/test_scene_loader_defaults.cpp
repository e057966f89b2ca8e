// What the scene loader reads from valid files (docs/scenes.md is the reference). This file: documented
// defaults and plain keys, the pair mixing rule, explicit walls, and the examples of docs/scenes.md;
// test_scene_loader_hopper.cpp and test_scene_loader_time_step.cpp hold the rest.
//
// [SECTION] Defaults and plain keys
// [SECTION] Materials and pairs
// [SECTION] Walls
// [SECTION] The examples of docs/scenes.md
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/scene/embedded_scene.h"
#include "core/scene/scene_loader.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

// [SECTION] Defaults and plain keys ------------------------------------------------------------------

TEST(SceneLoader, ParticlesSceneDefaults) {
  const LoadedScene loaded = load_scene_string(kMinimalParticles, "some/dir/minimal.toml");
  const Scene& s = loaded.scene;
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_EQ(s.name, "minimal");  // the file name without .toml
  EXPECT_EQ(s.source_path, "some/dir/minimal.toml");
  EXPECT_EQ(s.type, Scene::Type::Particles);
  EXPECT_EQ(s.seed, 1u);
  // [time]
  EXPECT_DOUBLE_EQ(s.dt, 1e-6);
  EXPECT_DOUBLE_EQ(s.end_time, 0.01);
  EXPECT_FALSE(s.allow_unsafe_dt);
  EXPECT_EQ(s.expected_impact_speed, 0.0);
  // [output]
  EXPECT_EQ(s.snapshot_every, 0.0);
  EXPECT_EQ(s.timeseries_every, 0.0);
  // [physics]
  EXPECT_EQ(s.gravity, Vec3d(0, 0, -9.81));
  EXPECT_EQ(s.normal_model, NormalForceModel::NonAttractive);
  EXPECT_DOUBLE_EQ(s.neighbor_skin, 0.3);
  EXPECT_DOUBLE_EQ(s.rebuild_trigger, 0.5);
  EXPECT_FALSE(s.removal_below_z.has_value());
  // [flow]
  EXPECT_DOUBLE_EQ(s.steady_after, 0.3);
  // [[materials]]
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_FALSE(s.materials[0].rigid);
  EXPECT_DOUBLE_EQ(s.materials[0].restitution, 0.5);
  EXPECT_DOUBLE_EQ(s.materials[0].friction, 0.5);
  // [[particles]]
  ASSERT_EQ(s.grains.size(), 1u);
  EXPECT_EQ(s.grains[0].velocity, Vec3d(0, 0, 0));
  EXPECT_EQ(s.grains[0].angular_velocity, Vec3d(0, 0, 0));
  EXPECT_EQ(s.grains[0].material, 0);
  // Nothing else.
  EXPECT_TRUE(s.walls.empty());
  EXPECT_FALSE(s.hopper.has_value());
  EXPECT_EQ(s.outlet_wall, -1);
}

TEST(SceneLoader, EveryOptionalKeyIsRead) {
  const std::string text = edited(
      edited(kMinimalParticles, "type = \"particles\"", "type = \"particles\"\nname = \"custom\"\nseed = 42"),
      "end_time = 0.01",
      "end_time = 0.01\nallow_unsafe_dt = true\nexpected_impact_speed = 3.5\n"
      "[output]\nsnapshot_every = 0.002\ntimeseries_every = 0.0005\n"
      "[physics]\ngravity = [1.0, 2, -3.0]\nnormal_force = \"attractive\"\nneighbor_skin = 0.5\n"
      "rebuild_trigger = 0.75\n"
      "removal_below_z = -0.25\n"
      "[flow]\nsteady_after = 0.125\n");
  const std::string with_particle = edited(text, "radius = 0.005",
                                           "radius = 0.005\nvelocity = [1.0, 0.0, -2.0]\n"
                                           "angular_velocity = [0.0, 30.0, 0.0]");
  const Scene s = load(with_particle, "ignored_name.toml");
  EXPECT_EQ(s.name, "custom");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_TRUE(s.allow_unsafe_dt);
  EXPECT_DOUBLE_EQ(s.expected_impact_speed, 3.5);
  EXPECT_DOUBLE_EQ(s.snapshot_every, 0.002);
  EXPECT_DOUBLE_EQ(s.timeseries_every, 0.0005);
  EXPECT_EQ(s.gravity, Vec3d(1, 2, -3));  // integers are accepted where numbers go
  EXPECT_EQ(s.normal_model, NormalForceModel::Attractive);
  EXPECT_DOUBLE_EQ(s.neighbor_skin, 0.5);
  EXPECT_DOUBLE_EQ(s.rebuild_trigger, 0.75);
  ASSERT_TRUE(s.removal_below_z.has_value());
  EXPECT_DOUBLE_EQ(*s.removal_below_z, -0.25);
  EXPECT_DOUBLE_EQ(s.steady_after, 0.125);
  ASSERT_EQ(s.grains.size(), 1u);
  EXPECT_EQ(s.grains[0].velocity, Vec3d(1, 0, -2));
  EXPECT_EQ(s.grains[0].angular_velocity, Vec3d(0, 30, 0));
  EXPECT_DOUBLE_EQ(s.grains[0].radius, 0.005);
}

TEST(SceneLoader, NormalForceNonAttractiveCanBeNamed) {
  const Scene s = load(edited(kMinimalParticles, "[[materials]]",
                              "[physics]\nnormal_force = \"non_attractive\"\n[[materials]]"));
  EXPECT_EQ(s.normal_model, NormalForceModel::NonAttractive);
}

TEST(SceneLoader, FileAndStringGiveTheSameScene) {
  const std::string path = sg::test::source_dir() + "/assets/scenes/hopper_default.toml";
  const LoadedScene from_file = load_scene_file(path);
  EXPECT_EQ(from_file.scene.source_path, path);
  EXPECT_EQ(from_file.scene.name, "hopper_default");
  EXPECT_EQ(from_file.scene.type, Scene::Type::Hopper);
  EXPECT_EQ(from_file.scene.seed, 2014u);
  // The copy compiled into the binary is the same file.
  const LoadedScene embedded = load_scene_string(embedded_default_scene(), "<embedded>");
  EXPECT_EQ(embedded.scene.name, "hopper_default");
  EXPECT_EQ(embedded.scene.dt, from_file.scene.dt);
  ASSERT_EQ(embedded.scene.grains.size(), from_file.scene.grains.size());
  for (std::size_t i = 0; i < embedded.scene.grains.size(); ++i)
    ASSERT_EQ(embedded.scene.grains[i].position, from_file.scene.grains[i].position) << "grain " << i;
}

// [SECTION] Materials and pairs ----------------------------------------------------------------------

const std::string kThreeMaterials = R"(
[scene]
type = "particles"

[time]
dt = 1e-6
end_time = 0.01

[[materials]]
name = "a"
youngs_modulus = 1e9
poisson_ratio = 0.25
density = 1000.0
restitution = 0.9
friction = 0.2

[[materials]]
name = "b"
youngs_modulus = 1e9
poisson_ratio = 0.25
density = 1000.0
restitution = 0.5
friction = 0.6

[[materials]]
name = "wall"
rigid = true
restitution = 0.3
friction = 0.9

[[particles]]
position = [0.0, 0.0, 0.01]
radius = 0.005
material = "a"
)";

TEST(SceneLoader, RigidMaterialReadsOnlyItsSurfaceProperties) {
  const Scene s = load(kThreeMaterials);
  ASSERT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.materials[2].name, "wall");
  EXPECT_TRUE(s.materials[2].rigid);
  EXPECT_EQ(s.materials[2].youngs_modulus, 0.0);
  EXPECT_EQ(s.materials[2].density, 0.0);
  EXPECT_DOUBLE_EQ(s.materials[2].restitution, 0.3);
  EXPECT_DOUBLE_EQ(s.materials[2].friction, 0.9);
  EXPECT_DOUBLE_EQ(s.materials[0].youngs_modulus, 1e9);
  EXPECT_DOUBLE_EQ(s.materials[0].poisson_ratio, 0.25);
  EXPECT_DOUBLE_EQ(s.materials[0].density, 1000.0);
}

TEST(SceneLoader, PairValuesAreTheArithmeticMeanByDefault) {
  const Scene s = load(kThreeMaterials);
  const int n = static_cast<int>(s.materials.size());
  ASSERT_EQ(s.pair_restitution.size(), static_cast<std::size_t>(n * n));
  ASSERT_EQ(s.pair_friction.size(), static_cast<std::size_t>(n * n));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      EXPECT_DOUBLE_EQ(s.pair_e(a, b), 0.5 * (s.materials[a].restitution + s.materials[b].restitution));
      EXPECT_DOUBLE_EQ(s.pair_mu(a, b), 0.5 * (s.materials[a].friction + s.materials[b].friction));
    }
  EXPECT_DOUBLE_EQ(s.pair_e(0, 1), 0.7);
  EXPECT_DOUBLE_EQ(s.pair_mu(0, 2), 0.55);
  EXPECT_DOUBLE_EQ(s.pair_e(1, 1), 0.5);  // a material with itself keeps its own value
}

TEST(SceneLoader, MaterialPairsOverrideBothOrdersAndOnlyWhatTheyName) {
  const Scene s = load(kThreeMaterials + R"(
[[material_pairs]]
a = "b"
b = "a"
restitution = 0.8

[[material_pairs]]
a = "a"
b = "wall"
friction = 0.1
)");
  EXPECT_DOUBLE_EQ(s.pair_e(0, 1), 0.8);
  EXPECT_DOUBLE_EQ(s.pair_e(1, 0), 0.8);
  EXPECT_DOUBLE_EQ(s.pair_mu(0, 1), 0.4);  // friction of (a, b) stays the mean
  EXPECT_DOUBLE_EQ(s.pair_mu(0, 2), 0.1);
  EXPECT_DOUBLE_EQ(s.pair_mu(2, 0), 0.1);
  EXPECT_DOUBLE_EQ(s.pair_e(0, 2), 0.6);   // restitution of (a, wall) stays the mean
  EXPECT_DOUBLE_EQ(s.pair_e(1, 2), 0.4);   // untouched pair
  EXPECT_DOUBLE_EQ(s.pair_mu(1, 2), 0.75);
}

TEST(SceneLoader, DefaultSceneGlassPerspexPairIsOverridden) {
  const Scene s =
      load_scene_file(sg::test::source_dir() + "/assets/scenes/hopper_default.toml").scene;
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_DOUBLE_EQ(s.pair_e(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(s.pair_mu(0, 1), 0.3);    // the mean would be 0.4
  EXPECT_DOUBLE_EQ(s.pair_mu(0, 0), 0.5);
}

// [SECTION] Walls ------------------------------------------------------------------------------------

TEST(SceneLoader, ExplicitWallsAreNormalised) {
  const Scene s = load(kThreeMaterials + R"(
[[walls]]
type = "plane"
point = [0.0, 0.0, -0.1]
normal = [0.0, 0.0, 2.0]
material = "wall"

[[walls]]
type = "rectangle"
center = [0.0, 0.5, 0.0]
normal = [0.0, 0.0, 3.0]
axis_u = [1.0, 0.0, 1.0]
size_u = 0.2
size_v = 0.1
slot_width = 0.02
slot_open = true
material = "wall"

[[walls]]
type = "rectangle"
center = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
axis_u = [0.0, 1.0, 0.0]
size_u = 0.3
size_v = 0.4
material = "a"
)");
  ASSERT_EQ(s.walls.size(), 3u);
  const Wall<double>& plane = s.walls[0];
  EXPECT_EQ(plane.kind, WallKind::Plane);
  EXPECT_EQ(plane.origin, Vec3d(0, 0, -0.1));
  EXPECT_EQ(plane.normal, Vec3d(0, 0, 1));
  EXPECT_EQ(plane.material, 2);

  const Wall<double>& rect = s.walls[1];
  EXPECT_EQ(rect.kind, WallKind::Rectangle);
  EXPECT_EQ(rect.origin, Vec3d(0, 0.5, 0));
  EXPECT_EQ(rect.normal, Vec3d(0, 0, 1));
  // axis_u loses its component along the normal; axis_v = normal × axis_u.
  EXPECT_EQ(rect.axis_u, Vec3d(1, 0, 0));
  EXPECT_EQ(rect.axis_v, Vec3d(0, 1, 0));
  EXPECT_DOUBLE_EQ(rect.half_u, 0.1);
  EXPECT_DOUBLE_EQ(rect.half_v, 0.05);
  EXPECT_DOUBLE_EQ(rect.slot_half_width, 0.01);
  EXPECT_TRUE(rect.slot_open);

  const Wall<double>& side = s.walls[2];
  EXPECT_EQ(side.axis_v, Vec3d(0, 0, 1));  // x × y = z
  EXPECT_EQ(side.slot_half_width, 0.0);
  EXPECT_FALSE(side.slot_open);
  EXPECT_EQ(side.material, 0);
  EXPECT_EQ(s.outlet_wall, -1);  // explicit slots are not the hopper outlet
}

// [SECTION] The examples of docs/scenes.md ---------------------------------------------------------

// The ```toml blocks of the scene reference that start with [scene] (complete scenes).
std::vector<std::string> doc_examples() {
  std::ifstream in(sg::test::source_dir() + "/docs/scenes.md");
  std::vector<std::string> blocks;
  std::string line, block;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line == "```toml") {
      inside = true;
      block.clear();
    } else if (inside && line == "```") {
      inside = false;
      if (block.rfind("[scene]", 0) == 0) blocks.push_back(block);
    } else if (inside) {
      block += line + "\n";
    }
  }
  return blocks;
}

TEST(SceneLoader, ExamplesOfTheReferenceLoadCleanly) {
  const std::vector<std::string> examples = doc_examples();
  ASSERT_GE(examples.size(), 2u) << "docs/scenes.md should show a hopper and a particles scene";
  bool hopper = false, particles = false;
  for (std::size_t i = 0; i < examples.size(); ++i) {
    SCOPED_TRACE("example " + std::to_string(i) + ":\n" + examples[i]);
    try {
      const LoadedScene loaded = load_scene_string(examples[i], "docs/scenes.md");
      EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front();
      hopper = hopper || loaded.scene.type == Scene::Type::Hopper;
      particles = particles || loaded.scene.type == Scene::Type::Particles;
    } catch (const SceneError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_TRUE(hopper);
  EXPECT_TRUE(particles);
}

}  // namespace
}  // namespace sg
