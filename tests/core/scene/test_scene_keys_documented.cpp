// docs/scenes.md against the loader: for every table of a scene file, the keys the loader accepts there
// (the "allowed here" list of its unknown-key error, taken over every variant of the table: each grain
// distribution, each wall type, dt or dt_fraction, hopper or silo) are the keys docs/scenes.md names
// in that table's section, and every key of the section's key tables is one the loader accepts. A key
// added to the loader without its documentation, or documented but not read, fails here.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using KeySet = std::set<std::string>;

// The backticked names in `text` (`a`, `b.c` is taken as written).
KeySet backticked(const std::string& text) {
  KeySet out;
  static const std::regex name("`([a-z_][a-z0-9_]*)`");
  for (std::sregex_iterator it(text.begin(), text.end(), name), end; it != end; ++it) out.insert((*it)[1]);
  return out;
}

struct Section {
  KeySet table_keys;  // first cells of its "| key |" tables, and the cells of "keys" columns
  KeySet mentioned;   // every backticked name anywhere in the section
};

// docs/scenes.md's "## [name]" and "## [[name]]" sections by name.
std::map<std::string, Section> documented() {
  std::istringstream doc(test::read_text(test::source_dir() + "/docs/scenes.md"));
  std::map<std::string, Section> out;
  static const std::regex heading(R"(^## \[\[?([a-z_]+)\]?\])");
  Section* at = nullptr;
  int keys_column = -1;  // the column of the table being read whose cells name keys (-1: not a key table)
  std::string line;
  while (std::getline(doc, line)) {
    std::smatch m;
    if (std::regex_search(line, m, heading)) {
      at = &out[m[1]];
      keys_column = -1;
      continue;
    }
    if (line.rfind("## ", 0) == 0) at = nullptr;
    if (!at) continue;
    for (const std::string& k : backticked(line)) at->mentioned.insert(k);
    if (line.rfind("|", 0) != 0) {
      keys_column = -1;
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    if (line.rfind("|--", 0) == 0 || line.rfind("|-", 0) == 0) continue;
    if (keys_column < 0) {  // a header row
      for (std::size_t c = 0; c < cells.size(); ++c)
        if (cells[c].find(" key ") != std::string::npos || cells[c].find(" keys ") != std::string::npos)
          keys_column = static_cast<int>(c);
      if (keys_column < 0) keys_column = 1000;  // a table of something else: none of its cells
      continue;
    }
    if (keys_column < static_cast<int>(cells.size()))
      for (const std::string& k : backticked(cells[keys_column])) at->table_keys.insert(k);
  }
  return out;
}

// The keys the loader accepts in the table that `probe_at` (a line of `text`) opens, read from the
// unknown-key error of a key "zz_probe" put right after that line.
KeySet allowed(const std::string& text, const std::string& probe_at) {
  const std::string probed = test::edited(text, probe_at + "\n", probe_at + "\nzz_probe = 1\n");
  for (const std::string& e : test::load_errors(probed)) {
    const std::size_t at = e.find("allowed here: ");
    if (e.find("zz_probe") == std::string::npos || at == std::string::npos) continue;
    KeySet keys;
    std::stringstream list(e.substr(at + 14));
    for (std::string k; std::getline(list, k, ',');) {
      k.erase(0, k.find_first_not_of(' '));
      keys.insert(k);
    }
    return keys;
  }
  ADD_FAILURE() << "no unknown-key error for a key after \"" << probe_at << "\" in:\n" << probed;
  return {};
}

const std::string kHopper = test::kNamedHopper + R"(
[output]
snapshot_every = 0.0

[physics]
gravity = [0.0, 0.0, -9.81]

[stability]
enabled = true

[flow]
steady_after = 0.1

[statistics]
sample_every = 0.01

[replicas]
count = 2

[[material_pairs]]
a = "glass"
b = "perspex"
friction = 0.3
)";

std::string silo() {
  return test::read_text(test::source_dir() + "/tests/data/scenes/small_silo.toml") + "\n[replicas]\ncount = 2\n";
}

TEST(SceneKeysDocumented, EveryTablesKeysAreTheLoadersAndDocumented) {
  std::map<std::string, KeySet> loader;
  auto add = [&loader](const std::string& section, const std::string& text, const std::string& probe_at) {
    for (const std::string& k : allowed(text, probe_at)) loader[section].insert(k);
  };
  for (const char* s :
       {"scene", "time", "output", "physics", "stability", "flow", "statistics", "hopper", "grains", "replicas"})
    add(s, kHopper, std::string("[") + s + "]");
  add("time", test::edited(kHopper, "dt_fraction = 0.1", "dt = 1e-6"), "[time]");
  add("grains",
      test::edited(kHopper, "diameter = 0.004",
                   "distribution = \"uniform\"\nmin_diameter = 0.003\nmax_diameter = 0.004"),
      "[grains]");
  add("grains",
      test::edited(kHopper, "diameter = 0.004",
                   "distribution = \"gaussian\"\nmin_diameter = 0.003\nmax_diameter = 0.004\nmean_diameter = 0.0035\n"
                   "std_diameter = 0.0002"),
      "[grains]");
  add("materials", kHopper, "[[materials]]\nname = \"glass\"");
  add("materials", kHopper, "[[materials]]\nname = \"perspex\"\nrigid = true");
  add("material_pairs", kHopper, "[[material_pairs]]");
  add("silo", silo(), "[silo]");
  add("replicas", silo(), "[replicas]");
  add("particles", test::kParticles, "[[particles]]\nposition = [0.0, 0.0, 0.01]");
  add("walls", test::kParticles, "[[walls]]\ntype = \"plane\"");
  add("walls", test::edited(test::kParticles, test::kPlaneWall, test::kRectangleWall),
      "[[walls]]\ntype = \"rectangle\"");

  const std::map<std::string, Section> docs = documented();
  for (const auto& [section, keys] : loader) {
    SCOPED_TRACE("[" + section + "]");
    const auto d = docs.find(section);
    ASSERT_NE(d, docs.end()) << "docs/scenes.md has no section ## [" << section << "]";
    for (const std::string& k : keys)
      EXPECT_TRUE(d->second.mentioned.count(k)) << "the loader reads `" << k << "`, docs/scenes.md does not name it";
    for (const std::string& k : d->second.table_keys)
      EXPECT_TRUE(keys.count(k)) << "docs/scenes.md lists `" << k << "`, the loader does not accept it";
  }
  for (const auto& [section, d] : docs)
    EXPECT_TRUE(loader.count(section)) << "docs/scenes.md documents [" << section << "], the test reads no such table";
}

// The quoted names in `text` ("a", "b").
std::set<std::string> quoted(const std::string& text) {
  std::set<std::string> out;
  static const std::regex name("\"([a-z_]+)\"");
  for (std::sregex_iterator it(text.begin(), text.end(), name), end; it != end; ++it) out.insert((*it)[1]);
  return out;
}

TEST(SceneKeysDocumented, TheSceneTypesAreTheLoaders) {
  std::set<std::string> loader;
  for (const std::string& e : test::load_errors(test::edited(test::kNamedHopper, "type = \"hopper\"", "type = \"zz\"")))
    if (e.find("scene.type") != std::string::npos && e.find("one of ") != std::string::npos)
      loader = quoted(e.substr(e.find("one of ")));
  ASSERT_FALSE(loader.empty()) << "no error names the allowed scene types";
  const std::string doc = test::read_text(test::source_dir() + "/docs/scenes.md");
  const std::size_t row = doc.find("| `type` | string");
  ASSERT_NE(row, std::string::npos) << "docs/scenes.md has no row for scene.type";
  const std::string line = doc.substr(row, doc.find('\n', row) - row);
  EXPECT_EQ(quoted(line.substr(line.rfind('|', line.size() - 2))), loader) << line;
}

}  // namespace
}  // namespace sg
