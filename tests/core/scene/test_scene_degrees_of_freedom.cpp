// physics.rotation and physics.dimensions: defaults, a 2D hopper built in one plane, and the refusals of
// core/scene/degrees_of_freedom.h, each naming the key, its line and what is allowed.
#include <gtest/gtest.h>

#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

const std::string kPlanarHopper = edited(kNamedHopper, "[hopper]", "[physics]\ndimensions = 2\n\n[hopper]");

TEST(SceneDegreesOfFreedom, DefaultsAreThreeDimensionsWithRotation) {
  const Scene s = load(kNamedHopper);
  EXPECT_TRUE(s.rotation);
  EXPECT_EQ(s.dimensions, 3);
  EXPECT_FALSE(s.hopper->planar);
}

// The fill of a 2D hopper is one row at y = W/2 (no jitter across the thickness).
TEST(SceneDegreesOfFreedom, PlanarHopperFillsOnePlane) {
  const Scene s = load(kPlanarHopper);
  EXPECT_EQ(s.dimensions, 2);
  ASSERT_TRUE(s.hopper->planar);
  ASSERT_FALSE(s.grains.empty());
  for (const auto& g : s.grains) EXPECT_EQ(g.position.y, 0.5 * s.hopper->thickness);
  const Scene q = load(kNamedHopper);  // the same hopper in 3D spreads its grains across the thickness
  bool spread = false;
  for (const auto& g : q.grains) spread = spread || g.position.y != q.grains[0].position.y;
  EXPECT_TRUE(spread);
}

TEST(SceneDegreesOfFreedom, RotationOffNeedsGrainsAtRest) {
  const std::string off = edited(kParticles, "gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -9.81]\nrotation = false");
  EXPECT_FALSE(load(off).rotation);
  const std::string spinning = edited(off, "position = [0.02, 0.0, 0.01]",
                                      "position = [0.02, 0.0, 0.01]\nangular_velocity = [0.0, 3.0, 0.0]");
  EXPECT_TRUE(rejected(spinning, line_of(spinning, "rotation = false"), "physics.rotation", {"grain 1", "[0, 0, 0]"}));
}

TEST(SceneDegreesOfFreedom, RefusedPlanarScenesNameWhatIsWrong) {
  const std::string planar = edited(kParticles, "gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, 0.0, -9.81]\ndimensions = 2");
  EXPECT_EQ(load(planar).dimensions, 2);  // both grains at y = 0, a floor with normal ⟂ y
  struct Bad { std::string from, to; std::vector<std::string> says; };
  for (const Bad& b : {Bad{"position = [0.02, 0.0, 0.01]", "position = [0.02, 0.001, 0.01]", {"one plane", "grain 1"}},
                       Bad{"position = [0.02, 0.0, 0.01]", "position = [0.02, 0.0, 0.01]\nvelocity = [0.0, 1.0, 0.0]",
                           {"velocity y = 0", "grain 1"}},
                       Bad{"position = [0.02, 0.0, 0.01]", "position = [0.02, 0.0, 0.01]\nangular_velocity = [1.0, 0.0, 0.0]",
                           {"spin about y only", "grain 1"}},
                       Bad{"gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, -1.0, -9.81]", {"gravity", "x–z plane"}},
                       Bad{"normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.6, 0.8]", {"wall 0 (plane)", "neither along y"}}}) {
    const std::string text = edited(planar, b.from, b.to);
    EXPECT_TRUE(rejected(text, line_of(text, "dimensions = 2"), "physics.dimensions", b.says)) << b.to;
  }
  // A plane facing ±y closer than a radius would push along y; one farther away is never touched.
  const std::string near_wall = planar + "\n[[walls]]\ntype = \"plane\"\npoint = [0.0, -0.004, 0.0]\n"
                                         "normal = [0.0, 1.0, 0.0]\nmaterial = \"floor\"\n";
  EXPECT_TRUE(rejected(near_wall, line_of(near_wall, "dimensions = 2"), "physics.dimensions", {"wall 1", "faces ±y"}));
  EXPECT_EQ(load(edited(near_wall, "point = [0.0, -0.004, 0.0]", "point = [0.0, -0.006, 0.0]")).walls.size(), 2u);
  const std::string bad_value = edited(planar, "dimensions = 2", "dimensions = 4");
  EXPECT_TRUE(rejected(bad_value, line_of(bad_value, "dimensions = 4"), "physics.dimensions", {"2", "3"}));
}

TEST(SceneDegreesOfFreedom, PlanarSiloIsRefused) {
  std::string silo = edited(kNamedHopper, "type = \"hopper\"", "type = \"silo\"");
  silo = edited(silo, "[hopper]\nwidth = 0.04\nthickness = 0.012", "[silo]\ndiameter = 0.04");
  silo = edited(silo, "outlet_width", "outlet_diameter");
  silo = edited(silo, "[silo]", "[physics]\ndimensions = 2\n\n[silo]");
  EXPECT_TRUE(rejected(silo, line_of(silo, "dimensions = 2"), "physics.dimensions", {"silo is 3D"}));
}

}  // namespace
}  // namespace sg
