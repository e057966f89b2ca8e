// Malformed scene files (see test_scene_errors_syntax.cpp): the materials, their pairs, and the time
// step they set.
//
// Each case is a small edit of one of two valid scenes (kNamedHopper, kParticles of
// support/scene_samples.h); the expected line is found from the edited text itself, so the cases stay
// right when the scenes change.
//
// [SECTION] Materials
// [SECTION] Time step
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/scene/scene_loader.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

// [SECTION] Materials --------------------------------------------------------------------------------

TEST(SceneErrors, AMissingKeyIsOneErrorNotAlsoOutOfRange) {
  const std::string text = edited(kNamedHopper, "youngs_modulus = 5.0e7\n", "");
  const std::vector<std::string> errors = load_errors(text);
  ASSERT_EQ(errors.size(), 1u) << listed(errors);
  EXPECT_NE(errors[0].find("materials[0].youngs_modulus: missing"), std::string::npos) << errors[0];
}

TEST(SceneWarnings, ARigidWallWithoutRestitutionOrFrictionSaysWhatEachPairGets) {
  std::string text = edited(kNamedHopper, "restitution = 0.6\n", "");
  text = edited(text, "restitution = 0.5", "restitution = 0.98");
  const std::vector<std::string> warnings = loads(text);
  ASSERT_EQ(warnings.size(), 1u) << listed(warnings);
  EXPECT_NE(warnings[0].find("materials[1].restitution: not given: 0.5 is assumed and averaged into its pairs "
                             "(perspex–glass e = 0.74)"),
            std::string::npos)
      << warnings[0];
  // A [[material_pairs]] entry for the pair settles it.
  EXPECT_TRUE(loads(text + "\n[[material_pairs]]\na = \"glass\"\nb = \"perspex\"\nrestitution = 0.9\n").empty());
  const std::string no_friction = edited(kNamedHopper, "friction = 0.3\n", "");
  const std::vector<std::string> w = loads(no_friction);
  ASSERT_EQ(w.size(), 1u) << listed(w);
  EXPECT_NE(w[0].find("materials[1].friction: not given"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("perspex–glass μ = 0.5"), std::string::npos) << w[0];
}

// Two grains at ±5000 m/s would pass through each other in one step: refused on their own speeds.
TEST(SceneErrors, GrainsFastEnoughToStepOverAContactAreRefused) {
  std::string text = edited(kParticles, "dt = 5e-7", "dt_fraction = 0.1");
  text = edited(text, "position = [0.0, 0.0, 0.01]\n", "position = [0.0, 0.0, 0.01]\nvelocity = [5000.0, 0.0, 0.0]\n");
  text = edited(text, "position = [0.02, 0.0, 0.01]\n",
                "position = [0.02, 0.0, 0.01]\nvelocity = [-5000.0, 0.0, 0.0]\n");
  EXPECT_TRUE(rejected(text, line_of(text, "dt_fraction = 0.1"), "time.dt_fraction",
                       {"the fastest grain (5e+03 m/s) travels", "more than half the smallest radius",
                        "contacts could be stepped over"}));
  EXPECT_FALSE(loads(edited(text, "dt_fraction = 0.1", "dt_fraction = 0.1\nallow_unsafe_dt = true")).empty());
  // Small enough steps resolve them; 5000 m/s is still beyond any hopper's grains (lab_bounds.h).
  const std::vector<std::string> w = loads(edited(text, "dt_fraction = 0.1", "dt_fraction = 0.01"));
  ASSERT_EQ(w.size(), 1u) << listed(w);
  EXPECT_NE(w[0].find("particles[0].velocity: 5000 m/s is above 50 m/s"), std::string::npos) << w[0];
}

TEST(SceneErrors, UnknownMaterialOfAParticle) {
  const std::string text = edited(kParticles, "radius = 0.005\nmaterial = \"steel\"\n\n",
                                  "radius = 0.005\nmaterial = \"stele\"\n\n");
  EXPECT_TRUE(rejected(text, line_of(text, "\"stele\""), "particles[0].material",
                       {"unknown material \"stele\"", "defined: \"floor\", \"steel\""}));
}

TEST(SceneErrors, UnknownMaterialOfTheGrains) {
  const std::string text = edited(kNamedHopper, "material = \"glass\"", "material = \"glas\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"glas\""), "grains.material",
                       {"unknown material \"glas\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, UnknownMaterialOfTheHopperWalls) {
  const std::string text = edited(kNamedHopper, "wall_material = \"perspex\"", "wall_material = \"acrylic\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"acrylic\""), "hopper.wall_material",
                       {"unknown material \"acrylic\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, UnknownWallMaterialIsNotReportedAgainForTheBottom) {
  // bottom_material falls back to wall_material; the key the user did not write stays quiet.
  const std::string text = edited(kNamedHopper, "wall_material = \"perspex\"", "wall_material = \"acrylic\"");
  for (const auto& e : load_errors(text)) EXPECT_EQ(e.find("bottom_material"), std::string::npos) << e;
}

TEST(SceneErrors, UnknownBottomMaterial) {
  const std::string text = edited(kNamedHopper, "wall_material = \"perspex\"",
                                  "wall_material = \"perspex\"\nbottom_material = \"steel\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"steel\""), "hopper.bottom_material",
                       {"unknown material \"steel\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, MaterialPairsWithoutAnyMaterialsDoNotCrash) {
  const std::string text = R"([scene]
type = "particles"
[time]
dt = 1e-6
end_time = 0.01
[[material_pairs]]
a = "x"
b = "y"
restitution = 0.5
friction = 0.1
)";
  EXPECT_TRUE(rejected(text, 1, "materials", {"at least one [[materials]] entry is required"}));
  EXPECT_TRUE(rejected(text, line_of(text, "a = \"x\""), "material_pairs[0].a",
                       {"unknown material \"x\"", "defined: none"}));
}

TEST(SceneErrors, DuplicateMaterialName) {
  const std::string text = edited(kNamedHopper, "name = \"perspex\"", "name = \"glass\"");
  // The second definition is the one refused.
  const int line = line_of(text, "rigid = true") - 1;
  EXPECT_TRUE(rejected(text, line, "materials[1].name", {"material \"glass\" is defined twice", "unique"}));
}

TEST(SceneErrors, MissingMaterials) {
  const std::string from = kParticles.substr(kParticles.find("[[materials]]"));
  const std::string text = edited(kParticles, from.substr(0, from.find("[[walls]]")), "");
  EXPECT_TRUE(rejected(text, 1, "materials", {"at least one [[materials]] entry is required"}));
}

TEST(SceneErrors, RigidMaterialForParticles) {
  const std::string text = edited(kParticles, "position = [0.02, 0.0, 0.01]\nradius = 0.005\nmaterial = \"steel\"",
                                  "position = [0.02, 0.0, 0.01]\nradius = 0.005\nmaterial = \"floor\"");
  const int line = line_of(text, "position = [0.02") + 2;
  EXPECT_TRUE(rejected(text, line, "particles[1].material",
                       {"material \"floor\" is rigid", "grains need an elastic material"}));
}

TEST(SceneErrors, RigidMaterialForHopperGrains) {
  const std::string text = edited(kNamedHopper, "material = \"glass\"", "material = \"perspex\"");
  EXPECT_TRUE(rejected(text, line_of(text, "count = 60") + 1, "grains.material",
                       {"material \"perspex\"", "rigid", "density"}));
}

TEST(SceneErrors, GrainMaterialWithoutDensity) {
  const std::string text = edited(kParticles, "density = 7850.0\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "position = [0.0, 0.0") + 2, "particles[0].material",
                       {"has no density", "density > 0"}));
}

TEST(SceneErrors, RigidMaterialWithElasticConstants) {
  const std::string text = edited(kNamedHopper, "rigid = true", "rigid = true\npoisson_ratio = 0.3");
  EXPECT_TRUE(rejected(text, line_of(text, "rigid = true"), "materials[1].rigid",
                       {"a rigid material has no youngs_modulus/poisson_ratio", "rigid = false"}));
}

TEST(SceneErrors, ElasticMaterialWithoutYoungsModulus) {
  const std::string text = edited(kNamedHopper, "youngs_modulus = 5.0e7\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "name = \"glass\"") - 1, "materials[0].youngs_modulus",
                       {"missing", "a number (Pa) is required"}));
}

TEST(SceneErrors, PoissonRatioOfOneHalf) {
  const std::string text = edited(kNamedHopper, "poisson_ratio = 0.3", "poisson_ratio = 0.5");
  EXPECT_TRUE(rejected(text, line_of(text, "poisson_ratio"), "materials[0].poisson_ratio", {"must be in (−1, 0.5)"}));
}

TEST(SceneErrors, PoissonRatioOfMinusOne) {
  const std::string text = edited(kParticles, "poisson_ratio = 0.3", "poisson_ratio = -1.0");
  EXPECT_TRUE(rejected(text, line_of(text, "poisson_ratio"), "materials[0].poisson_ratio", {"must be in (−1, 0.5)"}));
}

TEST(SceneErrors, RestitutionOfZero) {
  const std::string text = edited(kNamedHopper, "restitution = 0.5", "restitution = 0.0");
  EXPECT_TRUE(rejected(text, line_of(text, "restitution = 0.0"), "materials[0].restitution", {"must be in (0, 1]"}));
}

TEST(SceneErrors, RestitutionAboveOne) {
  const std::string text = edited(kNamedHopper, "restitution = 0.6", "restitution = 1.2");
  EXPECT_TRUE(rejected(text, line_of(text, "restitution = 1.2"), "materials[1].restitution", {"must be in (0, 1]"}));
}

TEST(SceneErrors, NegativeFriction) {
  const std::string text = edited(kNamedHopper, "friction = 0.3", "friction = -0.3");
  EXPECT_TRUE(rejected(text, line_of(text, "friction = -0.3"), "materials[1].friction", {"must be ≥ 0"}));
}

TEST(SceneErrors, NegativeYoungsModulus) {
  const std::string text = edited(kNamedHopper, "youngs_modulus = 5.0e7", "youngs_modulus = -5.0e7");
  EXPECT_TRUE(rejected(text, line_of(text, "youngs_modulus"), "materials[0].youngs_modulus", {"must be > 0 Pa"}));
}

TEST(SceneErrors, MaterialPairNamingAnUnknownMaterial) {
  const std::string text = kNamedHopper + "\n[[material_pairs]]\na = \"glass\"\nb = \"acrylic\"\nfriction = 0.2\n";
  EXPECT_TRUE(rejected(text, line_of(text, "b = \"acrylic\""), "material_pairs[0].b",
                       {"unknown material \"acrylic\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, MaterialPairMissingAMaterial) {
  const std::string text = kNamedHopper + "\n[[material_pairs]]\na = \"glass\"\nfriction = 0.2\n";
  EXPECT_TRUE(rejected(text, line_of(text, "[[material_pairs]]"), "material_pairs[0].b",
                       {"missing", "the name of a [[materials]] entry is required"}));
}

TEST(SceneErrors, MaterialPairRestitutionOutOfRange) {
  const std::string text = kNamedHopper + "\n[[material_pairs]]\na = \"glass\"\nb = \"perspex\"\nrestitution = 1.5\n";
  EXPECT_TRUE(rejected(text, line_of(text, "restitution = 1.5"), "material_pairs[0].restitution",
                       {"must be in (0, 1]"}));
}

// [SECTION] Time step --------------------------------------------------------------------------------

TEST(SceneErrors, BothDtAndDtFraction) {
  const std::string text = edited(kNamedHopper, "dt_fraction = 0.1", "dt = 1e-5\ndt_fraction = 0.1");
  EXPECT_TRUE(rejected(text, line_of(text, "dt = 1e-5"), "time.dt", {"give either dt or dt_fraction, not both"}));
}

TEST(SceneErrors, NeitherDtNorDtFraction) {
  const std::string text = edited(kNamedHopper, "dt_fraction = 0.1\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[time]"), "time.dt_fraction",
                       {"missing", "give dt (s) or dt_fraction (of T_R)"}));
}

TEST(SceneErrors, NegativeDt) {
  const std::string text = edited(kParticles, "dt = 5e-7", "dt = -5e-7");
  EXPECT_TRUE(rejected(text, line_of(text, "dt = -5e-7"), "time.dt", {"must be > 0 s"}));
}

TEST(SceneErrors, UnsafeDtFraction) {
  const std::string text = edited(kNamedHopper, "dt_fraction = 0.1", "dt_fraction = 0.6");
  EXPECT_TRUE(rejected(text, line_of(text, "dt_fraction = 0.6"), "time.dt_fraction",
                       {"dt = 0.6 T_R exceeds the safe limit 0.5 T_R", "time.allow_unsafe_dt = true"}));
}

TEST(SceneErrors, UnsafeAbsoluteDt) {
  // T_R of the steel grains (R = 5 mm) is 5.42 µs; 4 µs is 0.74 T_R.
  const std::string text = edited(kParticles, "dt = 5e-7", "dt = 4e-6");
  EXPECT_TRUE(rejected(text, line_of(text, "dt = 4e-6"), "time.dt",
                       {"exceeds the safe limit 0.5 T_R", "time.allow_unsafe_dt = true"}));
}

TEST(SceneErrors, UnsafeDtIsAcceptedWhenAllowedWithAWarning) {
  const std::string text = edited(kNamedHopper, "dt_fraction = 0.1", "dt_fraction = 0.6\nallow_unsafe_dt = true");
  std::vector<std::string> warnings;
  ASSERT_NO_THROW(warnings = loads(text));
  const std::string head = std::string(kFile) + ":" + std::to_string(line_of(text, "dt_fraction")) +
                           ": time.dt_fraction: ";
  ASSERT_EQ(warnings.size(), 1u) << listed(warnings);
  EXPECT_EQ(warnings[0].rfind(head, 0), 0u) << warnings[0];
  EXPECT_NE(warnings[0].find("dt = 0.6 T_R exceeds the safe limit 0.5 T_R"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("time.allow_unsafe_dt = true"), std::string::npos) << warnings[0];
}

TEST(SceneErrors, DtBetweenTheWarnAndRefuseLimitsWarns) {
  const std::string text = edited(kNamedHopper, "dt_fraction = 0.1", "dt_fraction = 0.3");
  std::vector<std::string> warnings;
  ASSERT_NO_THROW(warnings = loads(text));
  ASSERT_EQ(warnings.size(), 1u) << listed(warnings);
  const std::string head = std::string(kFile) + ":" + std::to_string(line_of(text, "dt_fraction")) +
                           ": time.dt_fraction: ";
  EXPECT_EQ(warnings[0].rfind(head, 0), 0u) << warnings[0];
  EXPECT_NE(warnings[0].find("dt = 0.3 T_R is above 0.2 T_R"), std::string::npos) << warnings[0];
}

TEST(SceneErrors, DtAtTheWarnLimitDoesNotWarn) {
  const std::string text = edited(kNamedHopper, "dt_fraction = 0.1", "dt_fraction = 0.2");
  std::vector<std::string> warnings;
  ASSERT_NO_THROW(warnings = loads(text));
  EXPECT_TRUE(warnings.empty()) << listed(warnings);
}

TEST(SceneErrors, NegativeEndTime) {
  const std::string text = edited(kNamedHopper, "end_time = 0.5", "end_time = -0.5");
  EXPECT_TRUE(rejected(text, line_of(text, "end_time = -0.5"), "time.end_time", {"must be > 0 s"}));
}

TEST(SceneErrors, MissingEndTime) {
  const std::string text = edited(kNamedHopper, "end_time = 0.5\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[time]"), "time.end_time", {"missing", "a number (s) is required"}));
}

TEST(SceneErrors, NegativeExpectedImpactSpeed) {
  const std::string text = edited(kNamedHopper, "end_time = 0.5", "end_time = 0.5\nexpected_impact_speed = -1");
  EXPECT_TRUE(rejected(text, line_of(text, "expected_impact_speed"), "time.expected_impact_speed",
                       {"must be ≥ 0 m/s"}));
}

}  // namespace
}  // namespace sg
