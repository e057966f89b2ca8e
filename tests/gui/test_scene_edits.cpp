#include <gtest/gtest.h>

#include "core/scene/time_step.h"
#include "gui/scene_edits.h"
#include "support/scene_samples.h"

namespace sg::gui {

namespace {

const SceneSource kSource{test::kNamedHopper, "tiny.toml"};

SceneEdits tiny_edits() { return current_edits(kSource, test::load(kSource.text)); }

// The loader's messages without their "file:line: " prefix (the edited text is re-serialised, so
// its lines differ from the file's).
std::vector<std::string> without_location(const std::vector<std::string>& errors) {
  std::vector<std::string> out;
  for (const std::string& e : errors) {
    std::size_t colon = e.find(": ");
    out.push_back(colon == std::string::npos ? e : e.substr(colon + 2));
  }
  return out;
}

std::vector<std::string> edit_errors(const SceneEdits& e) {
  try {
    load_edited_scene(kSource, e);
  } catch (const SceneError& err) {
    return err.errors();
  }
  return {};
}

}  // namespace

TEST(SceneEdits, CurrentValuesComeFromTheScene) {
  const SceneEdits e = tiny_edits();
  EXPECT_DOUBLE_EQ(e.outlet_width, 0.012);
  EXPECT_DOUBLE_EQ(e.friction, 0.5);
  EXPECT_DOUBLE_EQ(e.restitution, 0.5);
  EXPECT_DOUBLE_EQ(e.dt_fraction, 0.1);
  EXPECT_EQ(e.grain_count, 60);
}

TEST(SceneEdits, EditedValuesReachTheLoadedScene) {
  SceneEdits e = tiny_edits();
  e.outlet_width = 0.016, e.friction = 0.25, e.restitution = 0.7, e.dt_fraction = 0.05, e.grain_count = 40;
  const Scene s = load_edited_scene(kSource, e).scene;
  EXPECT_DOUBLE_EQ(s.hopper->outlet_width, 0.016);
  EXPECT_DOUBLE_EQ(s.pair_mu(s.hopper->grain_material, s.hopper->grain_material), 0.25);
  EXPECT_DOUBLE_EQ(s.pair_e(s.hopper->grain_material, s.hopper->grain_material), 0.7);
  EXPECT_DOUBLE_EQ(s.dt_fraction, 0.05);
  EXPECT_EQ(s.hopper->grain_count, 40);
  EXPECT_EQ(s.grains.size(), 40u);
  EXPECT_EQ(s.name, "tiny_hopper");  // the rest of the scene is kept
  EXPECT_EQ(apply_edits(kSource, e).name, "scene panel (tiny.toml)");
  EXPECT_EQ(apply_edits(apply_edits(kSource, e), e).name, "scene panel (tiny.toml)");
}

TEST(SceneEdits, AnAbsoluteDtIsReplacedByTheFraction) {
  const SceneSource absolute{test::edited(test::kNamedHopper, "dt_fraction = 0.1", "dt = 2e-6"), "dt.toml"};
  const Scene before = test::load(absolute.text);
  SceneEdits e = current_edits(absolute, before);
  EXPECT_NEAR(e.dt_fraction, compute_time_step(before).dt_over_rayleigh, 1e-12);
  e.dt_fraction = 0.15;
  EXPECT_DOUBLE_EQ(load_edited_scene(absolute, e).scene.dt_fraction, 0.15);
}

// Each refused value gets the message a scene file with that value gets, key and all.
TEST(SceneEdits, InvalidValuesAreRefusedWithTheSceneFilesMessages) {
  struct Case {
    const char* what;
    void (*edit)(SceneEdits&);
    std::string from, to;  // the same value written into the file
  };
  const Case cases[] = {
      {"negative outlet", [](SceneEdits& e) { e.outlet_width = -0.01; }, "outlet_width = 0.012", "outlet_width = -0.01"},
      {"outlet wider than the hopper", [](SceneEdits& e) { e.outlet_width = 0.05; }, "outlet_width = 0.012", "outlet_width = 0.05"},
      {"negative friction", [](SceneEdits& e) { e.friction = -0.2; }, "friction = 0.5", "friction = -0.2"},
      {"restitution above 1", [](SceneEdits& e) { e.restitution = 1.5; }, "restitution = 0.5\nfriction = 0.5", "restitution = 1.5\nfriction = 0.5"},
      {"zero dt fraction", [](SceneEdits& e) { e.dt_fraction = 0; }, "dt_fraction = 0.1", "dt_fraction = 0.0"},
      {"no grains", [](SceneEdits& e) { e.grain_count = 0; }, "count = 60", "count = 0"},
  };
  for (const Case& c : cases) {
    SceneEdits e = tiny_edits();
    c.edit(e);
    const std::vector<std::string> panel = edit_errors(e);
    ASSERT_FALSE(panel.empty()) << c.what << ": accepted";
    EXPECT_EQ(panel.front().rfind("scene panel (tiny.toml):", 0), 0u) << panel.front();
    const std::vector<std::string> file = test::load_errors(test::edited(test::kNamedHopper, c.from, c.to));
    EXPECT_EQ(without_location(panel), without_location(file)) << c.what << "\npanel:\n"
                                                               << test::listed(panel) << "file:\n" << test::listed(file);
  }
}

TEST(SceneEdits, ParticleScenesHaveNoPanel) {
  const SceneSource particles{test::kParticles, "p.toml"};
  EXPECT_THROW(current_edits(particles, test::load(particles.text)), std::invalid_argument);
}

}  // namespace sg::gui
