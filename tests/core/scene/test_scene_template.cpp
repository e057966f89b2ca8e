// `sandglass default-scene --all` (core/scene/scene_template.h): the template of every key, made from
// docs/scenes.md's key tables, loads as the default scene does, field by field (so every default the
// reference states for a key the template writes is the loader's), and names every documented key.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/scene/embedded_scene.h"
#include "core/scene/scene_loader.h"
#include "core/scene/scene_reference.h"
#include "core/scene/scene_template.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_fingerprint.h"

namespace sg {
namespace {

std::string scenes_md() { return test::read_text(test::source_dir() + "/docs/scenes.md"); }

void expect_same_scene(const std::string& text, const std::string& what) {
  const auto got = test::scene_fingerprint(load_scene_string(text, "<template>").scene);
  const auto want = test::scene_fingerprint(load_scene_string(embedded_default_scene(), "<embedded>").scene);
  for (const auto& [field, value] : want) {
    const auto it = got.find(field);
    ASSERT_NE(it, got.end()) << what << " has no " << field;
    EXPECT_EQ(it->second, value) << what << ": " << field << " differs from the default scene's";
  }
  EXPECT_EQ(got.size(), want.size()) << what;
}

TEST(SceneTemplate, LoadsAsTheDefaultSceneFieldByField) {
  const std::string text = scene_template(scenes_md(), embedded_default_scene());
  expect_same_scene(text, "the template");
  // It sets the keys the default scene leaves out, at their documented defaults.
  EXPECT_NE(text.find("\n[stability]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nneighbor_skin = 0.3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nfill_lattice = \"cubic\"\n"), std::string::npos) << text;
}

// A documented default the loader does not have is caught: the template written from a reference that
// gives neighbor_skin 0.4 loads to another scene.
TEST(SceneTemplate, AWrongDocumentedDefaultGivesAnotherScene) {
  std::string doc = scenes_md();
  const std::string row = "| `neighbor_skin`   | number | largest grain diameters | `0.3` |";
  ASSERT_NE(doc.find(row), std::string::npos) << "docs/scenes.md's neighbor_skin row changed";
  doc.replace(doc.find(row), row.size(), "| `neighbor_skin`   | number | largest grain diameters | `0.4` |");
  const Scene s = load_scene_string(scene_template(doc, embedded_default_scene()), "<template>").scene;
  EXPECT_EQ(s.neighbor_skin, 0.4);
}

// The keys the template writes, set or commented out ("# key = …"), by the table they are under.
std::map<std::string, std::set<std::string>> template_keys(const std::string& text) {
  std::map<std::string, std::set<std::string>> out;
  static const std::regex table(R"(^(?:# )?\[\[?([a-z_]+)\]?\])"), key(R"(^(?:# )?([a-z_][a-z0-9_]*) = )");
  std::istringstream in(text);
  std::string section;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_search(line, m, table)) section = m[1];
    else if (std::regex_search(line, m, key)) out[section].insert(m[1]);
  }
  return out;
}

TEST(SceneTemplate, NamesEveryDocumentedKeyUnderItsTable) {
  const std::string doc = scenes_md();
  const auto written = template_keys(scene_template(doc, embedded_default_scene()));
  const std::vector<DocumentedKey> keys = documented_scene_keys(doc);
  ASSERT_GT(keys.size(), 80u);
  for (const DocumentedKey& k : keys) {
    const auto it = written.find(k.section);
    EXPECT_TRUE(it != written.end() && it->second.count(k.key))
        << k.section << "." << k.key << " is not in the template";
  }
}

TEST(SceneReference, ReadsEachRowsCellsAndTellsLiteralDefaultsFromDescribedOnes) {
  std::map<std::string, DocumentedKey> by;
  for (const DocumentedKey& k : documented_scene_keys(scenes_md())) by[k.section + "." + k.key] = k;
  const DocumentedKey& skin = by.at("physics.neighbor_skin");
  EXPECT_EQ(skin.type, "number");
  EXPECT_EQ(skin.unit, "largest grain diameters");
  EXPECT_EQ(skin.fallback, "0.3");
  EXPECT_TRUE(skin.literal);
  EXPECT_EQ(skin.allowed, "(0, 2]");
  EXPECT_EQ(by.at("statistics.acceleration_level").unit, "|g|");  // "\|" in a cell is not a border
  EXPECT_TRUE(by.at("stability.enabled").literal);                // `true`
  EXPECT_FALSE(by.at("hopper.bottom_material").literal);          // `wall_material` names a key
  EXPECT_FALSE(by.at("hopper.removal_depth").literal);            // derived
  EXPECT_TRUE(by.at("materials.name").array);
  EXPECT_TRUE(by.count("replicas.outlet_diameter"));  // the second key of a key cell
  EXPECT_TRUE(by.count("grains.std_diameter"));       // a key of the distributions' "keys" column
}

// The command prints this build's template, and `sandglass check` accepts it.
TEST(SceneTemplate, DefaultSceneAllPrintsItAndCheckAcceptsIt) {
  const test::CliResult r = test::run_sandglass("default-scene --all");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, scene_template());
  const test::CliResult check = test::run_shell(test::cli_path() + " default-scene --all > " + testing::TempDir() +
                                                "/all_keys.toml && " + test::cli_path() + " check " +
                                                testing::TempDir() + "/all_keys.toml");
  EXPECT_EQ(check.code, 0) << check.output;
}

}  // namespace
}  // namespace sg
