// Malformed scene files: every one must be refused with a message that a user can act on, naming the
// file, the line, the dotted key and what is allowed there ("file:line: key: what; allowed").
//
// Each case is a small edit of one of two valid scenes (kHopper, kParticles) written out below; the
// expected line is found from the edited text itself, so the cases stay right when the scenes change.
//
// [SECTION] Helpers
// [SECTION] Syntax and structure
// [SECTION] Types and values
// [SECTION] Materials
// [SECTION] Time step
// [SECTION] Hopper and grains
// [SECTION] Walls and particles
// [SECTION] Several errors at once
// [SECTION] Every shipped scene loads
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene/scene_loader.h"

namespace sg {
namespace {

// [SECTION] Helpers ----------------------------------------------------------------------------------

constexpr const char* kFile = "bad.toml";

// A valid hopper scene of 60 grains (loads in well under a millisecond).
const std::string kHopper = R"(# tiny hopper
[scene]
name = "tiny_hopper"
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

// A valid particles scene: two steel grains above a rigid floor.
const std::string kParticles = R"(# two grains
[scene]
name = "two_grains"
type = "particles"

[time]
dt = 5e-7
end_time = 0.01

[physics]
gravity = [0.0, 0.0, -9.81]

[[materials]]
name = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7850.0
restitution = 0.9
friction = 0.3

[[materials]]
name = "floor"
rigid = true
restitution = 0.9
friction = 0.3

[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "floor"

[[particles]]
position = [0.0, 0.0, 0.01]
radius = 0.005
material = "steel"

[[particles]]
position = [0.02, 0.0, 0.01]
radius = 0.005
material = "steel"
)";

// The plane wall of kParticles, and a rectangle with a slot to put in its place.
const std::string kPlaneWall = R"([[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "floor")";
const std::string kRectangleWall = R"([[walls]]
type = "rectangle"
center = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
axis_u = [1.0, 0.0, 0.0]
size_u = 0.1
size_v = 0.05
slot_width = 0.01
material = "floor")";

// Occurrences of `needle` in `text`.
std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// `base` with `from`, which must occur exactly once, replaced by `to`.
std::string edited(const std::string& base, const std::string& from, const std::string& to) {
  if (count_of(base, from) != 1)
    throw std::logic_error("test scene edit: \"" + from + "\" must occur exactly once");
  std::string out = base;
  out.replace(out.find(from), from.size(), to);
  return out;
}

// 1-based line of the one line containing `marker`.
int line_of(const std::string& text, const std::string& marker) {
  if (count_of(text, marker) != 1)
    throw std::logic_error("test scene line: \"" + marker + "\" must occur exactly once");
  const std::size_t at = text.find(marker);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// The errors of loading `text`, or a single "loaded" marker if it loaded.
std::vector<std::string> load_errors(const std::string& text) {
  try {
    load_scene_string(text, kFile);
  } catch (const SceneError& e) {
    return e.errors();
  }
  return {};
}

std::string listed(const std::vector<std::string>& messages) {
  std::string s;
  for (const auto& m : messages) s += "\n  " + m;
  return s.empty() ? "\n  (none)" : s;
}

// Loading `text` throws SceneError, and one of its errors starts "bad.toml:<line>: <key>: " and
// contains every fragment of `says`.
::testing::AssertionResult rejected(const std::string& text, int line, const std::string& key,
                                    const std::vector<std::string>& says) {
  const std::vector<std::string> errors = load_errors(text);
  if (errors.empty()) return ::testing::AssertionFailure() << "the scene loaded; expected an error at " << key;
  const std::string head = std::string(kFile) + ":" + std::to_string(line) + ": " + key + ": ";
  for (const auto& e : errors) {
    if (e.rfind(head, 0) != 0) continue;
    bool all = true;
    for (const auto& f : says) all = all && e.find(f) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  std::string want;
  for (const auto& f : says) want += " [" + f + "]";
  return ::testing::AssertionFailure() << "no error starting \"" << head << "\" containing" << want
                                       << "; errors were:" << listed(errors);
}

// The load succeeds; returns its warnings.
std::vector<std::string> loads(const std::string& text) {
  return load_scene_string(text, kFile).warnings;
}

TEST(SceneErrors, BaseScenesAreValid) {
  EXPECT_TRUE(loads(kHopper).empty()) << listed(loads(kHopper));
  EXPECT_TRUE(loads(kParticles).empty()) << listed(loads(kParticles));
  EXPECT_TRUE(loads(edited(kParticles, kPlaneWall, kRectangleWall)).empty());
}

// [SECTION] Syntax and structure ---------------------------------------------------------------------

TEST(SceneErrors, TomlSyntaxErrorGivesLineAndColumn) {
  const std::string text = edited(kHopper, "width = 0.04", "width = = 0.04");
  const std::vector<std::string> errors = load_errors(text);
  ASSERT_EQ(errors.size(), 1u) << listed(errors);
  const std::string head = std::string(kFile) + ":" + std::to_string(line_of(text, "width = = 0.04")) + ":";
  ASSERT_EQ(errors[0].rfind(head, 0), 0u) << errors[0];
  // A column follows the line: "bad.toml:27:9: TOML syntax error: ...".
  const std::string rest = errors[0].substr(head.size());
  ASSERT_FALSE(rest.empty());
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(rest[0]))) << errors[0];
  EXPECT_NE(rest.find(": TOML syntax error: "), std::string::npos) << errors[0];
}

TEST(SceneErrors, TomlDuplicateKeyIsASyntaxError) {
  const std::string text = edited(kHopper, "height = 0.1\n", "height = 0.1\nheight = 0.2\n");
  const std::vector<std::string> errors = load_errors(text);
  ASSERT_EQ(errors.size(), 1u) << listed(errors);
  const std::string head = std::string(kFile) + ":" + std::to_string(line_of(text, "height = 0.2")) + ":";
  EXPECT_EQ(errors[0].rfind(head, 0), 0u) << errors[0];
  EXPECT_NE(errors[0].find("TOML syntax error"), std::string::npos) << errors[0];
}

TEST(SceneErrors, UnknownTopLevelTableListsTheAllowedOnes) {
  const std::string text = kHopper + "\n[viewer]\nfps = 30\n";
  EXPECT_TRUE(rejected(text, line_of(text, "[viewer]"), "viewer",
                       {"unknown key", "allowed here:", "scene", "time", "hopper", "grains", "materials"}));
}

TEST(SceneErrors, MisspelledTopLevelTableSuggestsTheRightOne) {
  const std::string text = edited(kParticles, "[physics]", "[physic]");
  EXPECT_TRUE(rejected(text, line_of(text, "[physic]"), "physic",
                       {"unknown key", "did you mean \"physics\"?", "allowed here:"}));
}

TEST(SceneErrors, MisspelledKeyInASectionSuggestsTheRightOne) {
  const std::string text = edited(kHopper, "outlet_width = 0.012", "outlet_widht = 0.012");
  const int line = line_of(text, "outlet_widht");
  EXPECT_TRUE(rejected(text, line, "hopper.outlet_widht",
                       {"unknown key", "did you mean \"outlet_width\"?", "allowed here:", "outlet_width"}));
  // The key it was meant to be is then missing, reported at the [hopper] header.
  EXPECT_TRUE(rejected(text, line_of(text, "[hopper]"), "hopper.outlet_width",
                       {"missing", "a number (m) is required"}));
}

TEST(SceneErrors, MissingSceneTable) {
  const std::string text =
      edited(kHopper, "[scene]\nname = \"tiny_hopper\"\ntype = \"hopper\"\nseed = 7\n", "");
  // Nothing to point at: the message is placed at the top of the document.
  EXPECT_TRUE(rejected(text, 1, "scene", {"missing [scene] table", "type = \"hopper\" or \"particles\""}));
}

TEST(SceneErrors, MissingSceneType) {
  const std::string text = edited(kHopper, "type = \"hopper\"\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[scene]"), "scene.type",
                       {"missing", "one of \"hopper\", \"silo\", \"particles\""}));
}

TEST(SceneErrors, BadSceneType) {
  const std::string text = edited(kHopper, "type = \"hopper\"", "type = \"funnel\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"funnel\""), "scene.type",
                       {"\"funnel\" is not allowed", "one of \"hopper\", \"silo\", \"particles\""}));
}

TEST(SceneErrors, MissingTimeTable) {
  const std::string text = edited(kParticles, "[time]\ndt = 5e-7\nend_time = 0.01\n", "");
  EXPECT_TRUE(rejected(text, 1, "time", {"missing [time] table", "end_time", "dt or dt_fraction"}));
}

TEST(SceneErrors, SectionThatIsNotATable) {
  // A bare key before the first header belongs to the top level.
  const std::string text = "flow = 0.3\n" + kParticles;
  EXPECT_TRUE(rejected(text, line_of(text, "flow = 0.3"), "flow",
                       {"expected a table [flow]", "got a number"}));
}

// [SECTION] Types and values -------------------------------------------------------------------------

TEST(SceneErrors, StringWhereANumberGoes) {
  const std::string text = edited(kHopper, "width = 0.04", "width = \"0.04\"");
  EXPECT_TRUE(rejected(text, line_of(text, "width = \"0.04\""), "hopper.width",
                       {"expected a number (m)", "got a string"}));
}

TEST(SceneErrors, FloatWhereAnIntegerGoes) {
  const std::string text = edited(kHopper, "count = 60", "count = 60.0");
  EXPECT_TRUE(rejected(text, line_of(text, "count = 60.0"), "grains.count",
                       {"expected an integer", "got a number"}));
}

TEST(SceneErrors, FloatSeed) {
  const std::string text = edited(kHopper, "seed = 7", "seed = 7.5");
  EXPECT_TRUE(rejected(text, line_of(text, "seed = 7.5"), "scene.seed", {"expected an integer"}));
}

TEST(SceneErrors, NegativeSeed) {
  const std::string text = edited(kHopper, "seed = 7", "seed = -7");
  EXPECT_TRUE(rejected(text, line_of(text, "seed = -7"), "scene.seed", {"must be ≥ 0"}));
}

TEST(SceneErrors, StringWhereABooleanGoes) {
  const std::string text = edited(kHopper, "end_time = 0.5", "end_time = 0.5\nallow_unsafe_dt = \"yes\"");
  EXPECT_TRUE(rejected(text, line_of(text, "allow_unsafe_dt"), "time.allow_unsafe_dt",
                       {"expected true or false", "got a string"}));
}

TEST(SceneErrors, IntegerWhereABooleanGoes) {
  const std::string text = edited(kHopper, "rigid = true", "rigid = 1");
  EXPECT_TRUE(rejected(text, line_of(text, "rigid = 1"), "materials[1].rigid",
                       {"expected true or false", "got an integer"}));
}

TEST(SceneErrors, BooleanWhereANumberGoes) {
  const std::string text = edited(kHopper, "height = 0.1", "height = true");
  EXPECT_TRUE(rejected(text, line_of(text, "height = true"), "hopper.height",
                       {"expected a number (m)", "got a boolean"}));
}

TEST(SceneErrors, NumberWhereAMaterialNameGoes) {
  const std::string text = edited(kHopper, "material = \"glass\"", "material = 0");
  EXPECT_TRUE(rejected(text, line_of(text, "material = 0"), "grains.material",
                       {"expected a string", "got an integer"}));
}

TEST(SceneErrors, VectorWithTwoElements) {
  const std::string text = edited(kParticles, "gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, -9.81]");
  EXPECT_TRUE(rejected(text, line_of(text, "gravity"), "physics.gravity",
                       {"expected an array of 3 finite numbers [x, y, z]", "m/s²"}));
}

TEST(SceneErrors, VectorWithAString) {
  const std::string text =
      edited(kParticles, "position = [0.0, 0.0, 0.01]", "position = [0.0, \"0\", 0.01]");
  EXPECT_TRUE(rejected(text, line_of(text, "\"0\""), "particles[0].position",
                       {"expected an array of 3 finite numbers"}));
}

TEST(SceneErrors, NanNumber) {
  const std::string text = edited(kHopper, "width = 0.04", "width = nan");
  EXPECT_TRUE(rejected(text, line_of(text, "width = nan"), "hopper.width", {"must be a finite number (m)"}));
}

TEST(SceneErrors, InfiniteNumber) {
  const std::string text = edited(kHopper, "end_time = 0.5", "end_time = inf");
  EXPECT_TRUE(rejected(text, line_of(text, "end_time = inf"), "time.end_time", {"must be a finite number (s)"}));
}

TEST(SceneErrors, InfiniteVectorElement) {
  const std::string text =
      edited(kParticles, "position = [0.02, 0.0, 0.01]", "position = [0.02, 0.0, -inf]");
  EXPECT_TRUE(rejected(text, line_of(text, "-inf"), "particles[1].position",
                       {"expected an array of 3 finite numbers"}));
}

TEST(SceneErrors, BadNormalForceChoice) {
  const std::string text = edited(kParticles, "gravity = [0.0, 0.0, -9.81]",
                                  "gravity = [0.0, 0.0, -9.81]\nnormal_force = \"repulsive\"");
  EXPECT_TRUE(rejected(text, line_of(text, "normal_force"), "physics.normal_force",
                       {"\"repulsive\" is not allowed", "one of \"non_attractive\", \"attractive\""}));
}

TEST(SceneErrors, NeighborSkinOutOfRange) {
  const std::string text = edited(kParticles, "gravity = [0.0, 0.0, -9.81]",
                                  "gravity = [0.0, 0.0, -9.81]\nneighbor_skin = 0");
  EXPECT_TRUE(rejected(text, line_of(text, "neighbor_skin"), "physics.neighbor_skin",
                       {"must be in (0, 2] diameters"}));
}

// [SECTION] Materials --------------------------------------------------------------------------------

TEST(SceneErrors, UnknownMaterialOfAParticle) {
  const std::string text =
      edited(kParticles, "radius = 0.005\nmaterial = \"steel\"\n\n", "radius = 0.005\nmaterial = \"stele\"\n\n");
  EXPECT_TRUE(rejected(text, line_of(text, "\"stele\""), "particles[0].material",
                       {"unknown material \"stele\"", "defined: \"floor\", \"steel\""}));
}

TEST(SceneErrors, UnknownMaterialOfTheGrains) {
  const std::string text = edited(kHopper, "material = \"glass\"", "material = \"glas\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"glas\""), "grains.material",
                       {"unknown material \"glas\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, UnknownMaterialOfTheHopperWalls) {
  const std::string text = edited(kHopper, "wall_material = \"perspex\"", "wall_material = \"acrylic\"");
  EXPECT_TRUE(rejected(text, line_of(text, "\"acrylic\""), "hopper.wall_material",
                       {"unknown material \"acrylic\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, UnknownWallMaterialIsNotReportedAgainForTheBottom) {
  // bottom_material falls back to wall_material; the key the user did not write stays quiet.
  const std::string text = edited(kHopper, "wall_material = \"perspex\"", "wall_material = \"acrylic\"");
  for (const auto& e : load_errors(text)) EXPECT_EQ(e.find("bottom_material"), std::string::npos) << e;
}

TEST(SceneErrors, UnknownBottomMaterial) {
  const std::string text =
      edited(kHopper, "wall_material = \"perspex\"", "wall_material = \"perspex\"\nbottom_material = \"steel\"");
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
  EXPECT_TRUE(rejected(text, line_of(text, "a = \"x\""), "material_pairs[0].a", {"unknown material \"x\"", "defined: none"}));
}

TEST(SceneErrors, DuplicateMaterialName) {
  const std::string text = edited(kHopper, "name = \"perspex\"", "name = \"glass\"");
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
  const std::string text = edited(kHopper, "material = \"glass\"", "material = \"perspex\"");
  EXPECT_TRUE(rejected(text, line_of(text, "count = 60") + 1, "grains.material",
                       {"material \"perspex\"", "rigid", "density"}));
}

TEST(SceneErrors, GrainMaterialWithoutDensity) {
  const std::string text = edited(kParticles, "density = 7850.0\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "position = [0.0, 0.0") + 2, "particles[0].material",
                       {"has no density", "density > 0"}));
}

TEST(SceneErrors, RigidMaterialWithElasticConstants) {
  const std::string text = edited(kHopper, "rigid = true", "rigid = true\npoisson_ratio = 0.3");
  EXPECT_TRUE(rejected(text, line_of(text, "rigid = true"), "materials[1].rigid",
                       {"a rigid material has no youngs_modulus/poisson_ratio", "rigid = false"}));
}

TEST(SceneErrors, ElasticMaterialWithoutYoungsModulus) {
  const std::string text = edited(kHopper, "youngs_modulus = 5.0e7\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "name = \"glass\"") - 1, "materials[0].youngs_modulus",
                       {"missing", "a number (Pa) is required"}));
}

TEST(SceneErrors, PoissonRatioOfOneHalf) {
  const std::string text = edited(kHopper, "poisson_ratio = 0.3", "poisson_ratio = 0.5");
  EXPECT_TRUE(rejected(text, line_of(text, "poisson_ratio"), "materials[0].poisson_ratio",
                       {"must be in (−1, 0.5)"}));
}

TEST(SceneErrors, PoissonRatioOfMinusOne) {
  const std::string text = edited(kParticles, "poisson_ratio = 0.3", "poisson_ratio = -1.0");
  EXPECT_TRUE(rejected(text, line_of(text, "poisson_ratio"), "materials[0].poisson_ratio",
                       {"must be in (−1, 0.5)"}));
}

TEST(SceneErrors, RestitutionOfZero) {
  const std::string text = edited(kHopper, "restitution = 0.5", "restitution = 0.0");
  EXPECT_TRUE(rejected(text, line_of(text, "restitution = 0.0"), "materials[0].restitution",
                       {"must be in (0, 1]"}));
}

TEST(SceneErrors, RestitutionAboveOne) {
  const std::string text = edited(kHopper, "restitution = 0.6", "restitution = 1.2");
  EXPECT_TRUE(rejected(text, line_of(text, "restitution = 1.2"), "materials[1].restitution",
                       {"must be in (0, 1]"}));
}

TEST(SceneErrors, NegativeFriction) {
  const std::string text = edited(kHopper, "friction = 0.3", "friction = -0.3");
  EXPECT_TRUE(rejected(text, line_of(text, "friction = -0.3"), "materials[1].friction", {"must be ≥ 0"}));
}

TEST(SceneErrors, NegativeYoungsModulus) {
  const std::string text = edited(kHopper, "youngs_modulus = 5.0e7", "youngs_modulus = -5.0e7");
  EXPECT_TRUE(rejected(text, line_of(text, "youngs_modulus"), "materials[0].youngs_modulus",
                       {"must be > 0 Pa"}));
}

TEST(SceneErrors, MaterialPairNamingAnUnknownMaterial) {
  const std::string text = kHopper + "\n[[material_pairs]]\na = \"glass\"\nb = \"acrylic\"\nfriction = 0.2\n";
  EXPECT_TRUE(rejected(text, line_of(text, "b = \"acrylic\""), "material_pairs[0].b",
                       {"unknown material \"acrylic\"", "defined: \"glass\", \"perspex\""}));
}

TEST(SceneErrors, MaterialPairMissingAMaterial) {
  const std::string text = kHopper + "\n[[material_pairs]]\na = \"glass\"\nfriction = 0.2\n";
  EXPECT_TRUE(rejected(text, line_of(text, "[[material_pairs]]"), "material_pairs[0].b",
                       {"missing", "the name of a [[materials]] entry is required"}));
}

TEST(SceneErrors, MaterialPairRestitutionOutOfRange) {
  const std::string text = kHopper + "\n[[material_pairs]]\na = \"glass\"\nb = \"perspex\"\nrestitution = 1.5\n";
  EXPECT_TRUE(rejected(text, line_of(text, "restitution = 1.5"), "material_pairs[0].restitution",
                       {"must be in (0, 1]"}));
}

// [SECTION] Time step --------------------------------------------------------------------------------

TEST(SceneErrors, BothDtAndDtFraction) {
  const std::string text = edited(kHopper, "dt_fraction = 0.1", "dt = 1e-5\ndt_fraction = 0.1");
  EXPECT_TRUE(rejected(text, line_of(text, "dt = 1e-5"), "time.dt",
                       {"give either dt or dt_fraction, not both"}));
}

TEST(SceneErrors, NeitherDtNorDtFraction) {
  const std::string text = edited(kHopper, "dt_fraction = 0.1\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[time]"), "time.dt_fraction",
                       {"missing", "give dt (s) or dt_fraction (of T_R)"}));
}

TEST(SceneErrors, NegativeDt) {
  const std::string text = edited(kParticles, "dt = 5e-7", "dt = -5e-7");
  EXPECT_TRUE(rejected(text, line_of(text, "dt = -5e-7"), "time.dt", {"must be > 0 s"}));
}

TEST(SceneErrors, UnsafeDtFraction) {
  const std::string text = edited(kHopper, "dt_fraction = 0.1", "dt_fraction = 0.6");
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
  const std::string text =
      edited(kHopper, "dt_fraction = 0.1", "dt_fraction = 0.6\nallow_unsafe_dt = true");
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
  const std::string text = edited(kHopper, "dt_fraction = 0.1", "dt_fraction = 0.3");
  std::vector<std::string> warnings;
  ASSERT_NO_THROW(warnings = loads(text));
  ASSERT_EQ(warnings.size(), 1u) << listed(warnings);
  const std::string head = std::string(kFile) + ":" + std::to_string(line_of(text, "dt_fraction")) +
                           ": time.dt_fraction: ";
  EXPECT_EQ(warnings[0].rfind(head, 0), 0u) << warnings[0];
  EXPECT_NE(warnings[0].find("dt = 0.3 T_R is above 0.2 T_R"), std::string::npos) << warnings[0];
}

TEST(SceneErrors, DtAtTheWarnLimitDoesNotWarn) {
  const std::string text = edited(kHopper, "dt_fraction = 0.1", "dt_fraction = 0.2");
  std::vector<std::string> warnings;
  ASSERT_NO_THROW(warnings = loads(text));
  EXPECT_TRUE(warnings.empty()) << listed(warnings);
}

TEST(SceneErrors, NegativeEndTime) {
  const std::string text = edited(kHopper, "end_time = 0.5", "end_time = -0.5");
  EXPECT_TRUE(rejected(text, line_of(text, "end_time = -0.5"), "time.end_time", {"must be > 0 s"}));
}

TEST(SceneErrors, MissingEndTime) {
  const std::string text = edited(kHopper, "end_time = 0.5\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[time]"), "time.end_time", {"missing", "a number (s) is required"}));
}

TEST(SceneErrors, NegativeExpectedImpactSpeed) {
  const std::string text = edited(kHopper, "end_time = 0.5", "end_time = 0.5\nexpected_impact_speed = -1");
  EXPECT_TRUE(rejected(text, line_of(text, "expected_impact_speed"), "time.expected_impact_speed",
                       {"must be ≥ 0 m/s"}));
}

// [SECTION] Hopper and grains ------------------------------------------------------------------------

TEST(SceneErrors, OutletWiderThanTheHopper) {
  const std::string text = edited(kHopper, "outlet_width = 0.012", "outlet_width = 0.05");
  EXPECT_TRUE(rejected(text, line_of(text, "outlet_width"), "hopper.outlet_width",
                       {"must be smaller than hopper.width"}));
}

TEST(SceneErrors, ThicknessSmallerThanAGrain) {
  const std::string text = edited(kHopper, "thickness = 0.012", "thickness = 0.003");
  EXPECT_TRUE(rejected(text, line_of(text, "thickness"), "hopper.thickness",
                       {"must be at least the largest grain diameter"}));
}

TEST(SceneErrors, GrainCountDoesNotFitTheHopperHeight) {
  const std::string text = edited(kHopper, "count = 60", "count = 1000");
  EXPECT_TRUE(rejected(text, line_of(text, "height = 0.1"), "hopper.height",
                       {"grains.count = 1000", "raise hopper.height", "lower grains.count"}));
}

TEST(SceneErrors, ZeroGrainCount) {
  const std::string text = edited(kHopper, "count = 60", "count = 0");
  EXPECT_TRUE(rejected(text, line_of(text, "count = 0"), "grains.count", {"must be in [1, 2e8]"}));
}

TEST(SceneErrors, NegativeOutletWidth) {
  const std::string text = edited(kHopper, "outlet_width = 0.012", "outlet_width = -0.012");
  EXPECT_TRUE(rejected(text, line_of(text, "outlet_width"), "hopper.outlet_width", {"must be > 0 m"}));
}

TEST(SceneErrors, FillSpacingOutOfRange) {
  const std::string text = edited(kHopper, "wall_material", "fill_spacing = 0.99\nwall_material");
  EXPECT_TRUE(rejected(text, line_of(text, "fill_spacing"), "hopper.fill_spacing",
                       {"must be in [1, 3] diameters"}));
}

TEST(SceneErrors, BadDischargeChoice) {
  const std::string text = edited(kHopper, "wall_material", "discharge = \"keep\"\nwall_material");
  EXPECT_TRUE(rejected(text, line_of(text, "discharge"), "hopper.discharge",
                       {"\"keep\" is not allowed", "one of \"recycle\", \"delete\""}));
}

TEST(SceneErrors, NonPositiveRemovalDepth) {
  const std::string text = edited(kHopper, "wall_material", "removal_depth = 0.0\nwall_material");
  EXPECT_TRUE(rejected(text, line_of(text, "removal_depth"), "hopper.removal_depth", {"must be > 0 m"}));
}

TEST(SceneErrors, BadDistributionName) {
  const std::string text = edited(kHopper, "diameter = 0.004", "distribution = \"lognormal\"\ndiameter = 0.004");
  EXPECT_TRUE(rejected(text, line_of(text, "lognormal"), "grains.distribution",
                       {"\"lognormal\" is not allowed", "one of \"monodisperse\", \"uniform\", \"gaussian\""}));
}

TEST(SceneErrors, MinDiameterAboveMaxDiameter) {
  const std::string text = edited(kHopper, "diameter = 0.004",
                                  "distribution = \"uniform\"\nmin_diameter = 0.005\nmax_diameter = 0.004");
  EXPECT_TRUE(rejected(text, line_of(text, "max_diameter"), "grains.max_diameter",
                       {"must be ≥ min_diameter"}));
}

TEST(SceneErrors, GaussianMeanOutsideItsBounds) {
  const std::string text = edited(kHopper, "diameter = 0.004",
                                  "distribution = \"gaussian\"\nmin_diameter = 0.003\nmax_diameter = 0.004\n"
                                  "mean_diameter = 0.005\nstd_diameter = 0.0002");
  EXPECT_TRUE(rejected(text, line_of(text, "mean_diameter"), "grains.mean_diameter",
                       {"must lie in [min_diameter, max_diameter]"}));
}

TEST(SceneErrors, DiameterOfTheWrongDistribution) {
  // A uniform distribution reads min/max; a lone `diameter` is then an unknown key.
  const std::string text = edited(kHopper, "diameter = 0.004",
                                  "distribution = \"uniform\"\nmin_diameter = 0.003\nmax_diameter = 0.004\n"
                                  "diameter = 0.004");
  EXPECT_TRUE(rejected(text, line_of(text, "\ndiameter") + 1, "grains.diameter",
                       {"unknown key", "allowed here:", "min_diameter", "max_diameter"}));
}

TEST(SceneErrors, HopperSceneWithoutGrainsTable) {
  const std::string text = edited(kHopper, "[grains]\ncount = 60\nmaterial = \"glass\"\ndiameter = 0.004\n", "");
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

// [SECTION] Several errors at once -------------------------------------------------------------------

TEST(SceneErrors, EveryErrorOfAFileIsReportedTogether) {
  std::string text = edited(kHopper, "poisson_ratio = 0.3", "poisson_ratio = 0.7");
  text = edited(text, "end_time = 0.5", "end_time = -1.0");
  text = edited(text, "outlet_width = 0.012", "outlet_widht = 0.012");
  text = edited(text, "count = 60", "count = \"sixty\"");
  text = edited(text, "wall_material = \"perspex\"", "wall_material = \"perspx\"");

  std::vector<std::string> errors;
  try {
    load_scene_string(text, kFile);
    FAIL() << "the scene loaded";
  } catch (const SceneError& e) {
    errors = e.errors();
    // what() lists them one per line.
    std::string joined;
    for (const auto& m : errors) joined += (joined.empty() ? "" : "\n") + m;
    EXPECT_EQ(std::string(e.what()), joined);
  }
  EXPECT_TRUE(rejected(text, line_of(text, "poisson_ratio"), "materials[0].poisson_ratio", {"(−1, 0.5)"}));
  EXPECT_TRUE(rejected(text, line_of(text, "end_time"), "time.end_time", {"must be > 0 s"}));
  EXPECT_TRUE(rejected(text, line_of(text, "outlet_widht"), "hopper.outlet_widht", {"did you mean \"outlet_width\"?"}));
  EXPECT_TRUE(rejected(text, line_of(text, "\"sixty\""), "grains.count", {"expected an integer"}));
  EXPECT_TRUE(rejected(text, line_of(text, "\"perspx\""), "hopper.wall_material", {"unknown material \"perspx\""}));
  EXPECT_GE(errors.size(), 5u) << listed(errors);
}

// [SECTION] Every shipped scene loads ----------------------------------------------------------------

TEST(SceneErrors, EveryShippedSceneLoads) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(SANDGLASS_SOURCE_DIR) / "assets" / "scenes";
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file() && entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 2u) << "no scenes under " << root;
  bool saw_validation = false;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    saw_validation = saw_validation || f.parent_path().filename() == "validation";
    try {
      const LoadedScene loaded = load_scene_file(f.string());
      EXPECT_GT(loaded.scene.dt, 0.0);
      EXPECT_FALSE(loaded.scene.materials.empty());
      EXPECT_TRUE(loaded.warnings.empty()) << listed(loaded.warnings);
    } catch (const SceneError& e) {
      ADD_FAILURE() << "refused:" << listed(e.errors());
    }
  }
  EXPECT_TRUE(saw_validation) << "the search did not descend into assets/scenes/validation";
}

TEST(SceneErrors, MissingFileNamesThePath) {
  const std::string path = std::string(SANDGLASS_SOURCE_DIR) + "/assets/scenes/no_such_scene.toml";
  try {
    load_scene_file(path);
    FAIL() << "loaded a file that does not exist";
  } catch (const SceneError& e) {
    ASSERT_EQ(e.errors().size(), 1u);
    EXPECT_EQ(e.errors()[0].rfind(path + ": cannot open the scene file", 0), 0u) << e.errors()[0];
  }
}

}  // namespace
}  // namespace sg
