// Malformed scene files: every one must be refused with a message that a user can act on, naming the
// file, the line, the dotted key and what is allowed there ("file:line: key: what; allowed"). This file:
// the syntax, the structure and the types of values; several errors at once; the shipped scenes.
// test_scene_errors_materials.cpp and test_scene_errors_geometry.cpp hold the other cases.
//
// Each case is a small edit of one of two valid scenes (kNamedHopper, kParticles of
// support/scene_samples.h); the expected line is found from the edited text itself, so the cases stay
// right when the scenes change.
//
// [SECTION] The base scenes
// [SECTION] Syntax and structure
// [SECTION] Types and values
// [SECTION] Several errors at once
// [SECTION] Every shipped scene loads
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "core/scene/scene_loader.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

// [SECTION] The base scenes --------------------------------------------------------------------------

TEST(SceneErrors, BaseScenesAreValid) {
  EXPECT_TRUE(loads(kNamedHopper).empty()) << listed(loads(kNamedHopper));
  EXPECT_TRUE(loads(kParticles).empty()) << listed(loads(kParticles));
  EXPECT_TRUE(loads(edited(kParticles, kPlaneWall, kRectangleWall)).empty());
}

// [SECTION] Syntax and structure ---------------------------------------------------------------------

TEST(SceneErrors, TomlSyntaxErrorGivesLineAndColumn) {
  const std::string text = edited(kNamedHopper, "width = 0.04", "width = = 0.04");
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
  const std::string text = edited(kNamedHopper, "height = 0.1\n", "height = 0.1\nheight = 0.2\n");
  const std::vector<std::string> errors = load_errors(text);
  ASSERT_EQ(errors.size(), 1u) << listed(errors);
  const std::string head = std::string(kFile) + ":" + std::to_string(line_of(text, "height = 0.2")) + ":";
  EXPECT_EQ(errors[0].rfind(head, 0), 0u) << errors[0];
  EXPECT_NE(errors[0].find("TOML syntax error"), std::string::npos) << errors[0];
}

TEST(SceneErrors, UnknownTopLevelTableListsTheAllowedOnes) {
  const std::string text = kNamedHopper + "\n[viewer]\nfps = 30\n";
  EXPECT_TRUE(rejected(text, line_of(text, "[viewer]"), "viewer",
                       {"unknown key", "allowed here:", "scene", "time", "hopper", "grains", "materials"}));
}

TEST(SceneErrors, MisspelledTopLevelTableSuggestsTheRightOne) {
  const std::string text = edited(kParticles, "[physics]", "[physic]");
  EXPECT_TRUE(rejected(text, line_of(text, "[physic]"), "physic",
                       {"unknown key", "did you mean \"physics\"?", "allowed here:"}));
}

TEST(SceneErrors, MisspelledKeyInASectionSuggestsTheRightOne) {
  const std::string text = edited(kNamedHopper, "outlet_width = 0.012", "outlet_widht = 0.012");
  const int line = line_of(text, "outlet_widht");
  EXPECT_TRUE(rejected(text, line, "hopper.outlet_widht",
                       {"unknown key", "did you mean \"outlet_width\"?", "allowed here:", "outlet_width"}));
  // The key it was meant to be is then missing, reported at the [hopper] header.
  EXPECT_TRUE(rejected(text, line_of(text, "[hopper]"), "hopper.outlet_width",
                       {"missing", "a number (m) is required"}));
}

TEST(SceneErrors, MissingSceneTable) {
  const std::string text = edited(kNamedHopper, "[scene]\nname = \"tiny_hopper\"\ntype = \"hopper\"\nseed = 7\n", "");
  // Nothing to point at: the message is placed at the top of the document.
  EXPECT_TRUE(rejected(text, 1, "scene", {"missing [scene] table", "type = \"hopper\", \"silo\" or \"particles\""}));
}

TEST(SceneErrors, MissingSceneType) {
  const std::string text = edited(kNamedHopper, "type = \"hopper\"\n", "");
  EXPECT_TRUE(rejected(text, line_of(text, "[scene]"), "scene.type",
                       {"missing", "one of \"hopper\", \"silo\", \"particles\""}));
}

TEST(SceneErrors, BadSceneType) {
  const std::string text = edited(kNamedHopper, "type = \"hopper\"", "type = \"funnel\"");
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
  EXPECT_TRUE(rejected(text, line_of(text, "flow = 0.3"), "flow", {"expected a table [flow]", "got a number"}));
}

// [SECTION] Types and values -------------------------------------------------------------------------

TEST(SceneErrors, StringWhereANumberGoes) {
  const std::string text = edited(kNamedHopper, "width = 0.04", "width = \"0.04\"");
  EXPECT_TRUE(rejected(text, line_of(text, "width = \"0.04\""), "hopper.width",
                       {"expected a number (m)", "got a string"}));
}

TEST(SceneErrors, FloatWhereAnIntegerGoes) {
  const std::string text = edited(kNamedHopper, "count = 60", "count = 60.0");
  EXPECT_TRUE(rejected(text, line_of(text, "count = 60.0"), "grains.count", {"expected an integer", "got a number"}));
}

TEST(SceneErrors, FloatSeed) {
  const std::string text = edited(kNamedHopper, "seed = 7", "seed = 7.5");
  EXPECT_TRUE(rejected(text, line_of(text, "seed = 7.5"), "scene.seed", {"expected an integer"}));
}

TEST(SceneErrors, ANameThatWouldLeaveTheOutputFolder) {
  for (const std::string bad : {"../../x", "..", ".", "a/b", "", "dir\\name"}) {
    const std::string text = edited(kNamedHopper, "name = \"tiny_hopper\"", "name = \"" + bad + "\"");
    EXPECT_TRUE(rejected(text, line_of(text, "name = \"" + bad + "\""), "scene.name",
                         {"cannot name the output folder sandglass-output/<name>"}))
        << bad;
  }
  EXPECT_NO_THROW(load(edited(kNamedHopper, "name = \"tiny_hopper\"", "name = \"hopper.6d-v2\"")));
}

TEST(SceneErrors, NegativeSeed) {
  const std::string text = edited(kNamedHopper, "seed = 7", "seed = -7");
  EXPECT_TRUE(rejected(text, line_of(text, "seed = -7"), "scene.seed", {"must be ≥ 0"}));
}

TEST(SceneErrors, StringWhereABooleanGoes) {
  const std::string text = edited(kNamedHopper, "end_time = 0.5", "end_time = 0.5\nallow_unsafe_dt = \"yes\"");
  EXPECT_TRUE(rejected(text, line_of(text, "allow_unsafe_dt"), "time.allow_unsafe_dt",
                       {"expected true or false", "got a string"}));
}

TEST(SceneErrors, IntegerWhereABooleanGoes) {
  const std::string text = edited(kNamedHopper, "rigid = true", "rigid = 1");
  EXPECT_TRUE(rejected(text, line_of(text, "rigid = 1"), "materials[1].rigid",
                       {"expected true or false", "got an integer"}));
}

TEST(SceneErrors, BooleanWhereANumberGoes) {
  const std::string text = edited(kNamedHopper, "height = 0.1", "height = true");
  EXPECT_TRUE(rejected(text, line_of(text, "height = true"), "hopper.height",
                       {"expected a number (m)", "got a boolean"}));
}

TEST(SceneErrors, NumberWhereAMaterialNameGoes) {
  const std::string text = edited(kNamedHopper, "material = \"glass\"", "material = 0");
  EXPECT_TRUE(rejected(text, line_of(text, "material = 0"), "grains.material",
                       {"expected a string", "got an integer"}));
}

TEST(SceneErrors, VectorWithTwoElements) {
  const std::string text = edited(kParticles, "gravity = [0.0, 0.0, -9.81]", "gravity = [0.0, -9.81]");
  EXPECT_TRUE(rejected(text, line_of(text, "gravity"), "physics.gravity",
                       {"expected an array of 3 finite numbers [x, y, z]", "m/s²"}));
}

TEST(SceneErrors, VectorWithAString) {
  const std::string text = edited(kParticles, "position = [0.0, 0.0, 0.01]", "position = [0.0, \"0\", 0.01]");
  EXPECT_TRUE(rejected(text, line_of(text, "\"0\""), "particles[0].position",
                       {"expected an array of 3 finite numbers"}));
}

TEST(SceneErrors, NanNumber) {
  const std::string text = edited(kNamedHopper, "width = 0.04", "width = nan");
  EXPECT_TRUE(rejected(text, line_of(text, "width = nan"), "hopper.width", {"must be a finite number (m)"}));
}

TEST(SceneErrors, InfiniteNumber) {
  const std::string text = edited(kNamedHopper, "end_time = 0.5", "end_time = inf");
  EXPECT_TRUE(rejected(text, line_of(text, "end_time = inf"), "time.end_time", {"must be a finite number (s)"}));
}

TEST(SceneErrors, InfiniteVectorElement) {
  const std::string text = edited(kParticles, "position = [0.02, 0.0, 0.01]", "position = [0.02, 0.0, -inf]");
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
  EXPECT_TRUE(rejected(text, line_of(text, "neighbor_skin"), "physics.neighbor_skin", {"must be in (0, 2] diameters"}));
}

TEST(SceneErrors, RebuildTriggerOutOfRange) {
  for (const char* value : {"0", "1.5", "-0.5"}) {
    const std::string text = edited(kParticles, "gravity = [0.0, 0.0, -9.81]",
                                    std::string("gravity = [0.0, 0.0, -9.81]\nrebuild_trigger = ") + value);
    EXPECT_TRUE(rejected(text, line_of(text, "rebuild_trigger"), "physics.rebuild_trigger",
                         {"must be in (0, 1] of the skin (0.5: no contact can be missed)"}))
        << value;
  }
}

// [SECTION] Several errors at once -------------------------------------------------------------------

TEST(SceneErrors, EveryErrorOfAFileIsReportedTogether) {
  std::string text = edited(kNamedHopper, "poisson_ratio = 0.3", "poisson_ratio = 0.7");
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
  const fs::path root = fs::path(sg::test::source_dir()) / "assets" / "scenes";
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
  const std::string path = sg::test::source_dir() + "/assets/scenes/no_such_scene.toml";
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
