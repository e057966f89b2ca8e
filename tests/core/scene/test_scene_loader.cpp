// What the scene loader reads from valid files: documented defaults, the pair mixing rule, the hopper's
// walls and its initial rain of grains, and the time step (docs/scenes.md is the reference).
//
// [SECTION] Helpers
// [SECTION] Defaults and plain keys
// [SECTION] Materials and pairs
// [SECTION] Walls
// [SECTION] Hopper walls
// [SECTION] Hopper rain
// [SECTION] Time step
// [SECTION] The examples of docs/scenes.md
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/embedded_scene.h"
#include "core/scene/scene_loader.h"
#include "core/scene/time_step.h"

namespace sg {
namespace {

// [SECTION] Helpers ----------------------------------------------------------------------------------

constexpr double kPi = 3.14159265358979323846;

// `base` with `from`, which must occur exactly once, replaced by `to`.
std::string edited(const std::string& base, const std::string& from, const std::string& to) {
  const std::size_t at = base.find(from);
  if (at == std::string::npos || base.find(from, at + 1) != std::string::npos)
    throw std::logic_error("test scene edit: \"" + from + "\" must occur exactly once");
  std::string out = base;
  out.replace(at, from.size(), to);
  return out;
}

Scene load(const std::string& text, const std::string& name = "scene.toml") {
  try {
    return load_scene_string(text, name).scene;
  } catch (const SceneError& e) {
    throw std::runtime_error(std::string("scene refused:\n") + e.what());
  }
}

// Only the required keys; everything else takes its default.
const std::string kMinimalParticles = R"(
[scene]
type = "particles"

[time]
dt = 1e-6
end_time = 0.01

[[materials]]
name = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7850.0

[[particles]]
position = [0.0, 0.0, 0.01]
radius = 0.005
material = "steel"
)";

// A hopper of 60 glass grains (d = 4 mm) in perspex walls, L = 40 mm, W = 12 mm, H = 0.1 m, D0 = 12 mm.
const std::string kHopper = R"(
[scene]
type = "hopper"
seed = 7

[time]
dt_fraction = 0.1
end_time = 0.5

[[materials]]
name = "glass"
youngs_modulus = 5.0e7
poisson_ratio = 0.3
density = 2500.0
restitution = 0.5
friction = 0.5

[[materials]]
name = "perspex"
rigid = true
restitution = 0.6
friction = 0.3

[hopper]
width = 0.04
thickness = 0.012
height = 0.1
outlet_width = 0.012
wall_material = "perspex"

[grains]
count = 60
material = "glass"
diameter = 0.004
)";

// Every pair of grains apart (touching allowed) and every grain inside the hopper's box.
void expect_inside_and_apart(const Scene& s) {
  ASSERT_TRUE(s.hopper.has_value());
  const HopperSpec& h = *s.hopper;
  const double tol = 1e-12;
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    const ExplicitGrain& g = s.grains[i];
    const double r = g.radius;
    ASSERT_GE(g.position.x - r, -0.5 * h.width - tol) << "grain " << i;
    ASSERT_LE(g.position.x + r, 0.5 * h.width + tol) << "grain " << i;
    ASSERT_GE(g.position.y - r, -tol) << "grain " << i;
    ASSERT_LE(g.position.y + r, h.thickness + tol) << "grain " << i;
    ASSERT_GE(g.position.z - r, -tol) << "grain " << i;
    ASSERT_LE(g.position.z + r, h.height + tol) << "grain " << i;
  }
  for (std::size_t i = 0; i < s.grains.size(); ++i)
    for (std::size_t j = i + 1; j < s.grains.size(); ++j) {
      const Vec3d d = s.grains[i].position - s.grains[j].position;
      const double reach = s.grains[i].radius + s.grains[j].radius;
      ASSERT_GE(std::sqrt(glm::dot(d, d)), reach - tol) << "grains " << i << " and " << j;
    }
}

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
  const std::string path = std::string(SANDGLASS_SOURCE_DIR) + "/assets/scenes/hopper_default.toml";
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
      load_scene_file(std::string(SANDGLASS_SOURCE_DIR) + "/assets/scenes/hopper_default.toml").scene;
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

// [SECTION] Hopper walls -----------------------------------------------------------------------------

TEST(SceneLoader, HopperDefaults) {
  const Scene s = load(kHopper);
  ASSERT_TRUE(s.hopper.has_value());
  const HopperSpec& h = *s.hopper;
  EXPECT_DOUBLE_EQ(h.width, 0.04);
  EXPECT_DOUBLE_EQ(h.thickness, 0.012);
  EXPECT_DOUBLE_EQ(h.height, 0.1);
  EXPECT_DOUBLE_EQ(h.outlet_width, 0.012);
  EXPECT_EQ(h.grain_count, 60);
  EXPECT_EQ(h.grain_material, 0);
  EXPECT_EQ(h.wall_material, 1);
  EXPECT_EQ(h.bottom_material, 1);  // defaults to wall_material
  EXPECT_EQ(h.sizes.kind, SizeDistribution::Kind::Monodisperse);
  EXPECT_DOUBLE_EQ(h.sizes.diameter, 0.004);
  EXPECT_DOUBLE_EQ(h.fill_spacing, 1.2);
  EXPECT_DOUBLE_EQ(h.settle_time, 0.4);
  EXPECT_EQ(h.discharge, HopperSpec::Discharge::Recycle);
  EXPECT_DOUBLE_EQ(h.removal_depth, 3 * 0.004);  // three largest diameters
  ASSERT_TRUE(s.removal_below_z.has_value());
  EXPECT_DOUBLE_EQ(*s.removal_below_z, -h.removal_depth);
}

TEST(SceneLoader, HopperOptionsAreRead) {
  const std::string text = edited(kHopper + "\n[[materials]]\nname = \"steel_plate\"\nrigid = true\n",
                                  "wall_material = \"perspex\"",
                                  "wall_material = \"perspex\"\nbottom_material = \"steel_plate\"\n"
                                  "settle_time = 0.25\nfill_spacing = 1.5\ndischarge = \"delete\"\n"
                                  "removal_depth = 0.05");
  // [physics] removal_below_z is replaced by the hopper's removal plane.
  const Scene s = load(edited(text, "[hopper]", "[physics]\nremoval_below_z = -1.0\n\n[hopper]"));
  ASSERT_TRUE(s.hopper.has_value());
  const HopperSpec& h = *s.hopper;
  EXPECT_EQ(h.bottom_material, 2);
  EXPECT_EQ(h.wall_material, 1);
  EXPECT_DOUBLE_EQ(h.settle_time, 0.25);
  EXPECT_DOUBLE_EQ(h.fill_spacing, 1.5);
  EXPECT_EQ(h.discharge, HopperSpec::Discharge::Delete);
  EXPECT_DOUBLE_EQ(h.removal_depth, 0.05);
  ASSERT_TRUE(s.removal_below_z.has_value());
  EXPECT_DOUBLE_EQ(*s.removal_below_z, -0.05);
  EXPECT_EQ(s.walls[s.outlet_wall].material, 2);
  for (int w = 0; w < 4; ++w) EXPECT_EQ(s.walls[w].material, 1) << "wall " << w;
}

TEST(SceneLoader, HopperBuildsFiveWalls) {
  const Scene s = load(kHopper);
  const double L = 0.04, W = 0.012, D0 = 0.012;
  ASSERT_EQ(s.walls.size(), 5u);
  ASSERT_EQ(s.outlet_wall, 4);

  // Side planes at x = ±L/2 and front/back planes at y = 0 and y = W, normals pointing inside.
  struct Want { Vec3d normal; double offset; };  // plane: normal · x = offset
  const Want planes[4] = {{{1, 0, 0}, -0.5 * L}, {{-1, 0, 0}, -0.5 * L}, {{0, 1, 0}, 0.0}, {{0, -1, 0}, -W}};
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE("wall " + std::to_string(i));
    const Wall<double>& w = s.walls[i];
    EXPECT_EQ(w.kind, WallKind::Plane);
    EXPECT_EQ(w.normal, planes[i].normal);
    EXPECT_DOUBLE_EQ(glm::dot(w.normal, w.origin), planes[i].offset);
    EXPECT_EQ(w.material, 1);
  }

  // The bottom: a rectangle at z = 0 covering the floor, with a closed slot of width D0 centred at x = 0.
  const Wall<double>& b = s.walls[4];
  EXPECT_EQ(b.kind, WallKind::Rectangle);
  EXPECT_EQ(b.origin, Vec3d(0, 0.5 * W, 0));
  EXPECT_EQ(b.normal, Vec3d(0, 0, 1));
  EXPECT_EQ(b.axis_u, Vec3d(1, 0, 0));
  EXPECT_EQ(b.axis_v, Vec3d(0, 1, 0));
  EXPECT_DOUBLE_EQ(b.half_u, 0.5 * L);
  EXPECT_DOUBLE_EQ(b.half_v, 0.5 * W);
  EXPECT_DOUBLE_EQ(b.slot_half_width, 0.5 * D0);
  EXPECT_FALSE(b.slot_open);
  EXPECT_EQ(b.material, 1);
}

TEST(SceneLoader, ExplicitWallsComeBeforeTheHoppers) {
  const Scene s = load(kHopper + R"(
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.05]
normal = [0.0, 0.0, -1.0]
material = "perspex"
)");
  ASSERT_EQ(s.walls.size(), 6u);
  EXPECT_EQ(s.walls[0].normal, Vec3d(0, 0, -1));
  EXPECT_EQ(s.outlet_wall, 5);
  EXPECT_EQ(s.walls[5].kind, WallKind::Rectangle);
}

// [SECTION] Hopper rain ------------------------------------------------------------------------------

TEST(SceneLoader, RainGivesTheRequestedGrainCount) {
  for (int count : {1, 15, 16, 17, 60, 300}) {
    SCOPED_TRACE("count " + std::to_string(count));
    const Scene s = load(edited(kHopper, "count = 60", "count = " + std::to_string(count)));
    ASSERT_EQ(s.grains.size(), static_cast<std::size_t>(count));
    for (const ExplicitGrain& g : s.grains) {
      EXPECT_DOUBLE_EQ(g.radius, 0.002);
      EXPECT_EQ(g.material, 0);
      EXPECT_EQ(g.velocity, Vec3d(0, 0, 0));
      EXPECT_EQ(g.angular_velocity, Vec3d(0, 0, 0));
    }
    expect_inside_and_apart(s);
  }
}

TEST(SceneLoader, RainIsDeterministicForASeed) {
  const Scene a = load(kHopper);
  const Scene b = load(kHopper);
  const Scene c = load(edited(kHopper, "seed = 7", "seed = 8"));
  ASSERT_EQ(a.grains.size(), b.grains.size());
  ASSERT_EQ(a.grains.size(), c.grains.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.grains.size(); ++i) {
    ASSERT_EQ(a.grains[i].position, b.grains[i].position) << "grain " << i;  // bit for bit
    ASSERT_EQ(a.grains[i].radius, b.grains[i].radius) << "grain " << i;
    if (a.grains[i].position != c.grains[i].position) ++differ;
  }
  EXPECT_EQ(differ, a.grains.size()) << "another seed must move every grain";
}

TEST(SceneLoader, RainOfTheDefaultSceneIsInsideAndApart) {
  const Scene s =
      load_scene_file(std::string(SANDGLASS_SOURCE_DIR) + "/assets/scenes/hopper_default.toml").scene;
  ASSERT_EQ(s.grains.size(), 3000u);
  expect_inside_and_apart(s);
}

TEST(SceneLoader, RainOfAUniformDistributionIsInsideAndApart) {
  const Scene s = load(edited(kHopper, "diameter = 0.004",
                              "distribution = \"uniform\"\nmin_diameter = 0.002\nmax_diameter = 0.004"));
  ASSERT_EQ(s.hopper->sizes.kind, SizeDistribution::Kind::Uniform);
  ASSERT_EQ(s.grains.size(), 60u);
  double rmin = 1, rmax = 0;
  for (const ExplicitGrain& g : s.grains) {
    EXPECT_GE(g.radius, 0.001);
    EXPECT_LE(g.radius, 0.002);
    rmin = std::min(rmin, g.radius);
    rmax = std::max(rmax, g.radius);
  }
  EXPECT_LT(rmin, 0.0013);  // the draws spread over the range
  EXPECT_GT(rmax, 0.0017);
  expect_inside_and_apart(s);
}

TEST(SceneLoader, RainOfAGaussianDistributionStaysInItsBounds) {
  const Scene s = load(edited(kHopper, "diameter = 0.004",
                              "distribution = \"gaussian\"\nmin_diameter = 0.003\nmax_diameter = 0.004\n"
                              "mean_diameter = 0.0035\nstd_diameter = 0.0003"));
  const SizeDistribution& d = s.hopper->sizes;
  ASSERT_EQ(d.kind, SizeDistribution::Kind::Gaussian);
  EXPECT_DOUBLE_EQ(d.mean_diameter, 0.0035);
  EXPECT_DOUBLE_EQ(d.std_diameter, 0.0003);
  double mean = 0;
  for (const ExplicitGrain& g : s.grains) {
    EXPECT_GE(2 * g.radius, 0.003);
    EXPECT_LE(2 * g.radius, 0.004);
    mean += 2 * g.radius / static_cast<double>(s.grains.size());
  }
  EXPECT_NEAR(mean, 0.0035, 0.0002);
  expect_inside_and_apart(s);
}

TEST(SceneLoader, RainInAHopperNarrowerThanTheLatticeSpacing) {
  // L = 2 d and a spacing of 2.5 d: one column of grains, which must still clear the side walls.
  const Scene s = load(edited(edited(edited(kHopper, "width = 0.04", "width = 0.008"), "outlet_width = 0.012",
                                     "outlet_width = 0.006\nfill_spacing = 2.5"),
                              "count = 60", "count = 8"));
  ASSERT_EQ(s.grains.size(), 8u);
  expect_inside_and_apart(s);
}

TEST(SceneLoader, RainThatJustFitsStaysBelowTheHopperTop) {
  // 16 grains a layer (8 × 2 at spacing s = 4.8 mm): 160 grains are 10 layers, whose centres jitter up
  // to (s − d)/2 = 0.4 mm about 9.5 s, so their tops reach up to 10 s = 48 mm.
  const Scene s = load(edited(edited(kHopper, "count = 60", "count = 160"), "height = 0.1", "height = 0.048"));
  ASSERT_EQ(s.grains.size(), 160u);
  expect_inside_and_apart(s);
  // A little lower and they no longer fit.
  EXPECT_THROW(load_scene_string(edited(edited(kHopper, "count = 60", "count = 160"), "height = 0.1",
                                        "height = 0.0477"),
                                 "scene.toml"),
               SceneError);
}

// [SECTION] Time step --------------------------------------------------------------------------------

TEST(SceneLoader, RayleighTimeOfGlassGrains) {
  // T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E / (2 (1 + ν)); glass E = 50 MPa, ν = 0.3,
  // ρ = 2500 kg/m³, R = 2 mm.
  const double R = 0.002, rho = 2500, E = 5e7, nu = 0.3;
  const double G = E / (2 * (1 + nu));
  const double t_r = kPi * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
  EXPECT_NEAR(t_r, 7.74036e-5, 1e-10);

  const Scene s = load(kHopper);
  const TimeStepReport rep = compute_time_step(s);
  EXPECT_NEAR(rep.rayleigh_time, t_r, 1e-12 * t_r);
  EXPECT_NEAR(s.dt, 0.1 * t_r, 1e-12 * t_r);  // dt = dt_fraction × T_R
  EXPECT_DOUBLE_EQ(s.dt_fraction, 0.1);
  EXPECT_NEAR(rep.dt_over_rayleigh, 0.1, 1e-12);
}

TEST(SceneLoader, RayleighTimeUsesTheSmallestGrain) {
  const Scene s = load(edited(kHopper, "diameter = 0.004",
                              "distribution = \"uniform\"\nmin_diameter = 0.002\nmax_diameter = 0.004"));
  const double G = 5e7 / 2.6;
  const double t_r = kPi * 0.001 * std::sqrt(2500 / G) / (0.1631 * 0.3 + 0.8766);
  EXPECT_NEAR(compute_time_step(s).rayleigh_time, t_r, 1e-12 * t_r);
  EXPECT_NEAR(s.dt, 0.1 * t_r, 1e-12 * t_r);
}

TEST(SceneLoader, AbsoluteDtIsKept) {
  const Scene s = load(kMinimalParticles);
  EXPECT_DOUBLE_EQ(s.dt, 1e-6);
  EXPECT_EQ(s.dt_fraction, 0.0);
  // Steel, R = 5 mm: T_R = 5.4217 µs.
  EXPECT_NEAR(compute_time_step(s).rayleigh_time, 5.4217e-6, 1e-9);
}

TEST(SceneLoader, ImpactSpeedOfAHopperIsFreeFallFromItsTop) {
  const Scene s = load(kHopper);
  const TimeStepReport rep = compute_time_step(s);
  EXPECT_NEAR(rep.impact_speed, std::sqrt(2 * 9.81 * 0.1), 1e-12);
  EXPECT_GT(rep.contact_time, 0.0);
}

TEST(SceneLoader, ImpactSpeedOfParticlesIsTwiceTheFastestOrTheirFreeFall) {
  // Fastest grain 1.5 m/s → 3 m/s; the 0.2 m height span gives √(2 g 0.2) ≈ 1.98 m/s.
  const std::string two = kMinimalParticles + R"(
[[particles]]
position = [0.0, 0.0, 0.21]
velocity = [0.0, 1.5, 0.0]
radius = 0.005
material = "steel"
)";
  EXPECT_NEAR(compute_time_step(load(two)).impact_speed, 3.0, 1e-12);
  const std::string slow = edited(two, "velocity = [0.0, 1.5, 0.0]", "velocity = [0.0, 0.5, 0.0]");
  EXPECT_NEAR(compute_time_step(load(slow)).impact_speed, std::sqrt(2 * 9.81 * 0.2), 1e-12);
}

TEST(SceneLoader, ImpactSpeedFromTheSceneWins) {
  const Scene s = load(edited(kHopper, "end_time = 0.5", "end_time = 0.5\nexpected_impact_speed = 0.7"));
  const TimeStepReport rep = compute_time_step(s);
  EXPECT_DOUBLE_EQ(rep.impact_speed, 0.7);
  EXPECT_EQ(rep.impact_speed_source, "scene");
}

// [SECTION] The examples of docs/scenes.md ---------------------------------------------------------

// The ```toml blocks of the scene reference that start with [scene] (complete scenes).
std::vector<std::string> doc_examples() {
  std::ifstream in(std::string(SANDGLASS_SOURCE_DIR) + "/docs/scenes.md");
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
