// Malformed scene files (see test_scene_errors_syntax.cpp): the hopper and its grains, the walls and the
// explicit particles.
//
// Each case is a small edit of one of two valid scenes (kNamedHopper, kParticles of
// support/scene_samples.h); the expected line is found from the edited text itself, so the cases stay
// right when the scenes change.
//
// [SECTION] Hopper and grains
// [SECTION] Walls and particles
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/scene/scene_loader.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

// [SECTION] Hopper and grains ------------------------------------------------------------------------

TEST(SceneErrors, OutletWiderThanTheHopper) {
  const std::string text = edited(kNamedHopper, "outlet_width = 0.012", "outlet_width = 0.05");
  EXPECT_TRUE(rejected(text, line_of(text, "outlet_width"), "hopper.outlet_width",
                       {"must be smaller than hopper.width"}));
}

TEST(SceneErrors, ThicknessSmallerThanAGrain) {
  const std::string text = edited(kNamedHopper, "thickness = 0.012", "thickness = 0.003");
  EXPECT_TRUE(rejected(text, line_of(text, "thickness"), "hopper.thickness",
                       {"must be at least the largest grain diameter"}));
}

TEST(SceneErrors, GrainCountDoesNotFitTheHopperHeight) {
  const std::string text = edited(kNamedHopper, "count = 60", "count = 1000");
  EXPECT_TRUE(rejected(text, line_of(text, "height = 0.1"), "hopper.height",
                       {"grains.count = 1000", "raise hopper.height", "lower grains.count"}));
}

TEST(SceneErrors, ZeroGrainCount) {
  const std::string text = edited(kNamedHopper, "count = 60", "count = 0");
  EXPECT_TRUE(rejected(text, line_of(text, "count = 0"), "grains.count", {"must be in [1, 2e8]"}));
}

TEST(SceneErrors, NegativeOutletWidth) {
  const std::string text = edited(kNamedHopper, "outlet_width = 0.012", "outlet_width = -0.012");
  EXPECT_TRUE(rejected(text, line_of(text, "outlet_width"), "hopper.outlet_width", {"must be > 0 m"}));
}

TEST(SceneErrors, FillSpacingOutOfRange) {
  const std::string text = edited(kNamedHopper, "wall_material", "fill_spacing = 0.99\nwall_material");
  EXPECT_TRUE(rejected(text, line_of(text, "fill_spacing"), "hopper.fill_spacing",
                       {"must be in [1, 3] diameters"}));
}

TEST(SceneErrors, BadDischargeChoice) {
  const std::string text = edited(kNamedHopper, "wall_material", "discharge = \"keep\"\nwall_material");
  EXPECT_TRUE(rejected(text, line_of(text, "discharge"), "hopper.discharge",
                       {"\"keep\" is not allowed", "one of \"recycle\", \"delete\""}));
}

TEST(SceneErrors, NonPositiveRemovalDepth) {
  const std::string text = edited(kNamedHopper, "wall_material", "removal_depth = 0.0\nwall_material");
  EXPECT_TRUE(rejected(text, line_of(text, "removal_depth"), "hopper.removal_depth", {"must be > 0 m"}));
}

TEST(SceneErrors, BadDistributionName) {
  const std::string text = edited(kNamedHopper, "diameter = 0.004", "distribution = \"lognormal\"\ndiameter = 0.004");
  EXPECT_TRUE(rejected(text, line_of(text, "lognormal"), "grains.distribution",
                       {"\"lognormal\" is not allowed", "one of \"monodisperse\", \"uniform\", \"gaussian\""}));
}

TEST(SceneErrors, MinDiameterAboveMaxDiameter) {
  const std::string text = edited(kNamedHopper, "diameter = 0.004",
                                  "distribution = \"uniform\"\nmin_diameter = 0.005\nmax_diameter = 0.004");
  EXPECT_TRUE(rejected(text, line_of(text, "max_diameter"), "grains.max_diameter",
                       {"must be ≥ min_diameter"}));
}

TEST(SceneErrors, GaussianMeanOutsideItsBounds) {
  const std::string text = edited(kNamedHopper, "diameter = 0.004",
                                  "distribution = \"gaussian\"\nmin_diameter = 0.003\nmax_diameter = 0.004\n"
                                  "mean_diameter = 0.005\nstd_diameter = 0.0002");
  EXPECT_TRUE(rejected(text, line_of(text, "mean_diameter"), "grains.mean_diameter",
                       {"must lie in [min_diameter, max_diameter]"}));
}

TEST(SceneErrors, DiameterOfTheWrongDistribution) {
  // A uniform distribution reads min/max; a lone `diameter` is then an unknown key.
  const std::string text = edited(kNamedHopper, "diameter = 0.004",
                                  "distribution = \"uniform\"\nmin_diameter = 0.003\nmax_diameter = 0.004\n"
                                  "diameter = 0.004");
  EXPECT_TRUE(rejected(text, line_of(text, "\ndiameter") + 1, "grains.diameter",
                       {"unknown key", "allowed here:", "min_diameter", "max_diameter"}));
}

TEST(SceneErrors, HopperSceneWithoutGrainsTable) {
  const std::string text = edited(kNamedHopper, "[grains]\ncount = 60\nmaterial = \"glass\"\ndiameter = 0.004\n", "");
  EXPECT_TRUE(rejected(text, 1, "grains", {"missing [grains] table", "type \"hopper\""}));
}

// [SECTION] Walls and particles ----------------------------------------------------------------------

TEST(SceneErrors, NegativeRadius) {
  const std::string text = edited(kParticles, "position = [0.02, 0.0, 0.01]\nradius = 0.005",
                                  "position = [0.02, 0.0, 0.01]\nradius = -0.005");
  EXPECT_TRUE(rejected(text, line_of(text, "radius = -0.005"), "particles[1].radius", {"must be > 0 m"}));
}

TEST(SceneErrors, ZeroRadius) {
  const std::string text = edited(kParticles, "position = [0.0, 0.0, 0.01]\nradius = 0.005",
                                  "position = [0.0, 0.0, 0.01]\nradius = 0");
  EXPECT_TRUE(rejected(text, line_of(text, "radius = 0\n"), "particles[0].radius", {"must be > 0 m"}));
}

TEST(SceneErrors, MissingPosition) {
  const std::string text = edited(kParticles, "position = [0.02, 0.0, 0.01]\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[[particles]]\nradius") , "particles[1].position",
                       {"missing", "[x, y, z] in m is required"}));
}

TEST(SceneErrors, OverlappingExplicitGrainsNameBoth) {
  const std::string text = edited(kParticles, "position = [0.02, 0.0, 0.01]", "position = [0.008, 0.0, 0.01]");
  const int first = line_of(text, "position = [0.0, 0.0, 0.01]");
  EXPECT_TRUE(rejected(text, line_of(text, "position = [0.008"), "particles[1].position",
                       {"overlaps particles[0] (line " + std::to_string(first) + ")", "must start apart"}));
}

TEST(SceneErrors, ParticlesSceneWithNoParticles) {
  const std::string text = kParticles.substr(0, kParticles.find("[[particles]]"));
  EXPECT_TRUE(rejected(text, 1, "particles", {"needs at least one [[particles]] entry"}));
}

TEST(SceneErrors, WallNormalZero) {
  const std::string text = edited(kParticles, "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]");
  EXPECT_TRUE(rejected(text, line_of(text, "normal"), "walls[0].normal", {"must not be the zero vector"}));
}

TEST(SceneErrors, UnknownWallType) {
  const std::string text = edited(kParticles, "type = \"plane\"", "type = \"sphere\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"sphere\""), "walls[0].type",
                       {"\"sphere\" is not allowed", "one of \"plane\", \"rectangle\""}));
}

TEST(SceneErrors, PlaneWithoutPoint) {
  const std::string text = edited(kParticles, "point = [0.0, 0.0, 0.0]\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[[walls]]"), "walls[0].point", {"missing", "a point [x, y, z]"}));
}

TEST(SceneErrors, RectangleAxisParallelToItsNormal) {
  const std::string text = edited(edited(kParticles, kPlaneWall, kRectangleWall), "axis_u = [1.0, 0.0, 0.0]",
                                  "axis_u = [0.0, 0.0, 2.0]");
  EXPECT_TRUE(rejected(text, line_of(text, "axis_u"), "walls[0].axis_u", {"must not be parallel to the normal"}));
}

TEST(SceneErrors, SlotWiderThanTheRectangle) {
  const std::string text =
      edited(edited(kParticles, kPlaneWall, kRectangleWall), "slot_width = 0.01", "slot_width = 0.2");
  EXPECT_TRUE(rejected(text, line_of(text, "slot_width"), "walls[0].slot_width",
                       {"must be ≥ 0 and smaller than size_u"}));
}

TEST(SceneErrors, RectangleWithoutSize) {
  const std::string text = edited(edited(kParticles, kPlaneWall, kRectangleWall), "size_v = 0.05\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[[walls]]"), "walls[0].size_v", {"missing", "a number (m) is required"}));
}

TEST(SceneErrors, MissingSizeIsNotAlsoBlamedOnTheSlot) {
  const std::string text = edited(edited(kParticles, kPlaneWall, kRectangleWall), "size_u = 0.1\n", "");
  const std::vector<std::string> errors = load_errors(text);
  EXPECT_TRUE(rejected(text, line_of(text, "[[walls]]"), "walls[0].size_u", {"missing"}));
  for (const auto& e : errors) EXPECT_EQ(e.find("slot_width"), std::string::npos) << e;
}

TEST(SceneErrors, PointKeyOnARectangleIsUnknown) {
  const std::string text =
      edited(edited(kParticles, kPlaneWall, kRectangleWall), "center = ", "point = ");
  EXPECT_TRUE(rejected(text, line_of(text, "point = "), "walls[0].point",
                       {"unknown key", "allowed here:", "center"}));
  EXPECT_TRUE(rejected(text, line_of(text, "[[walls]]"), "walls[0].center", {"missing"}));
}

}  // namespace
}  // namespace sg
