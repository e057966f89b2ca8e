// What the scene loader builds from a [hopper] table: its walls and its initial rain of grains
// (docs/scenes.md is the reference).
//
// [SECTION] Helpers
// [SECTION] Hopper walls
// [SECTION] Hopper rain
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/scene/scene_loader.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

// [SECTION] Helpers ----------------------------------------------------------------------------------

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

// [SECTION] Hopper walls -----------------------------------------------------------------------------

TEST(SceneLoader, HopperDefaults) {
  const Scene s = load(kUnnamedHopper);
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
  const std::string text = edited(kUnnamedHopper + "\n[[materials]]\nname = \"steel_plate\"\nrigid = true\n",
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
  const Scene s = load(kUnnamedHopper);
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
  const Scene s = load(kUnnamedHopper + R"(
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
    const Scene s = load(edited(kUnnamedHopper, "count = 60", "count = " + std::to_string(count)));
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
  const Scene a = load(kUnnamedHopper);
  const Scene b = load(kUnnamedHopper);
  const Scene c = load(edited(kUnnamedHopper, "seed = 7", "seed = 8"));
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
      load_scene_file(sg::test::source_dir() + "/assets/scenes/hopper_default.toml").scene;
  ASSERT_EQ(s.grains.size(), 3000u);
  expect_inside_and_apart(s);
}

TEST(SceneLoader, RainOfAUniformDistributionIsInsideAndApart) {
  const Scene s = load(edited(kUnnamedHopper, "diameter = 0.004",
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
  const Scene s = load(edited(kUnnamedHopper, "diameter = 0.004",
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
  const Scene s = load(edited(edited(edited(kUnnamedHopper, "width = 0.04", "width = 0.008"), "outlet_width = 0.012",
                                     "outlet_width = 0.006\nfill_spacing = 2.5"),
                              "count = 60", "count = 8"));
  ASSERT_EQ(s.grains.size(), 8u);
  expect_inside_and_apart(s);
}

TEST(SceneLoader, RainThatJustFitsStaysBelowTheHopperTop) {
  // 16 grains a layer (8 × 2 at spacing s = 4.8 mm): 160 grains are 10 layers, whose centres jitter up
  // to (s − d)/2 = 0.4 mm about 9.5 s, so their tops reach up to 10 s = 48 mm.
  const Scene s = load(edited(edited(kUnnamedHopper, "count = 60", "count = 160"), "height = 0.1", "height = 0.048"));
  ASSERT_EQ(s.grains.size(), 160u);
  expect_inside_and_apart(s);
  // A little lower and they no longer fit.
  EXPECT_THROW(load_scene_string(edited(edited(kUnnamedHopper, "count = 60", "count = 160"), "height = 0.1",
                                        "height = 0.0477"),
                                 "scene.toml"),
               SceneError);
}

}  // namespace
}  // namespace sg
