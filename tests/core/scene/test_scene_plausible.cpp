// Values a scene may hold but no hopper has: lengths and speeds outside a laboratory's (warned, with the
// unit), a removal depth deeper than the hopper and a gravity beyond any centrifuge (refused), control
// characters in a name, and the errors one mistake must not multiply.
#include <gtest/gtest.h>

#include <string>

#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

// Whether one of `messages` contains `text`.
bool any_says(const std::vector<std::string>& messages, const std::string& text) {
  for (const std::string& m : messages)
    if (m.find(text) != std::string::npos) return true;
  return false;
}

TEST(ScenePlausible, AHopperInMillimetresIsWarnedAboutAtEachKeyWithTheUnit) {
  std::string mm = edited(kNamedHopper, "diameter = 0.004", "diameter = 4");
  mm = edited(mm, "width = 0.04", "width = 160");
  mm = edited(mm, "height = 0.1", "height = 300");
  mm = edited(mm, "outlet_width = 0.012", "outlet_width = 24");
  mm = edited(mm, "thickness = 0.012", "thickness = 12");
  const std::vector<std::string> w = loads(mm);
  const std::string at = std::string(kFile) + ":";
  EXPECT_TRUE(any_says(w, at + std::to_string(line_of(mm, "diameter = 4")) +
                              ": grains.diameter: 4 m is outside 1e-05 … 0.5 m, the grains of any laboratory hopper; "
                              "lengths are in metres (4 mm is 0.004 m)"))
      << listed(w);
  EXPECT_TRUE(any_says(w, at + std::to_string(line_of(mm, "width = 160")) + ": hopper.width: 160 m is above 50 m"))
      << listed(w);
  EXPECT_TRUE(any_says(w, "hopper.height: 300 m is above 50 m")) << listed(w);
  EXPECT_FALSE(any_says(w, "hopper.thickness")) << "12 m is large but not beyond 50 m: " << listed(w);
  EXPECT_TRUE(loads(kNamedHopper).empty()) << listed(loads(kNamedHopper));
}

TEST(ScenePlausible, TinyGrainsAndFastParticlesAreWarnedAbout) {
  const std::string dust = edited(edited(kMinimalParticles, "radius = 0.005", "radius = 2e-6"), "dt = 1e-6",
                                  "dt_fraction = 0.1");
  const std::vector<std::string> fine = loads(dust);
  EXPECT_TRUE(any_says(fine, "particles[0].radius: 2e-06 m is outside 5e-06 … 0.25 m")) << listed(fine);
  const std::string fast = edited(kMinimalParticles, "radius = 0.005", "radius = 0.005\nvelocity = [0, 0, -80]");
  const std::vector<std::string> w = loads(fast);
  EXPECT_TRUE(any_says(w, "particles[0].velocity: 80 m/s is above 50 m/s")) << listed(w);
}

TEST(ScenePlausible, ARemovalDepthBeyondTheHopperIsRefused) {
  const std::string deep = edited(kNamedHopper, "outlet_width = 0.012", "outlet_width = 0.012\nremoval_depth = 1e300");
  EXPECT_TRUE(rejected(deep, line_of(deep, "removal_depth"), "hopper.removal_depth",
                       {"must be > 0 m and at most hopper.height (0.1 m)", "count as discharged"}));
  EXPECT_TRUE(
      loads(edited(kNamedHopper, "outlet_width = 0.012", "outlet_width = 0.012\nremoval_depth = 0.05")).empty());
}

TEST(ScenePlausible, AGravityBeyondAnyCentrifugeIsRefused) {
  const std::string huge = kNamedHopper + "\n[physics]\ngravity = [0.0, 0.0, -1e300]\n";
  EXPECT_TRUE(rejected(huge, line_of(huge, "gravity"), "physics.gravity", {"|g| = 1e+300 m/s² is beyond 1e+05 m/s²"}));
  EXPECT_TRUE(loads(kNamedHopper + "\n[physics]\ngravity = [0.0, 0.0, -98.1]\n").empty());
}

TEST(ScenePlausible, AnErrorInGrainsOfAHopperWithReplicasIsReportedOnce) {
  const std::string text = edited(kNamedHopper, "diameter = 0.004", "diameter = -0.004") + "\n[replicas]\ncount = 2\n";
  const std::vector<std::string> errors = load_errors(text);
  ASSERT_EQ(errors.size(), 1u) << listed(errors);
  EXPECT_NE(errors[0].find("grains.diameter"), std::string::npos) << listed(errors);
}

TEST(ScenePlausible, ControlCharactersInTheNameAreRefusedWithTheKeyAndLine) {
  for (const std::string& c : {"\\u007f", "\\u0085", "\\u0000", "\\u001b", "\\u009f", "\\t"}) {
    const std::string text = edited(kNamedHopper, "name = \"tiny_hopper\"", "name = \"a" + c + "b\"");
    EXPECT_TRUE(rejected(text, 3, "scene.name", {"cannot name the output folder", "control characters"})) << c;
    for (const std::string& e : load_errors(text))
      for (const char raw : {'\x1b', '\x7f', '\0', '\t'}) EXPECT_EQ(e.find(raw), std::string::npos) << c << ": " << e;
  }
  EXPECT_TRUE(loads(edited(kNamedHopper, "name = \"tiny_hopper\"", "name = \"trémie_6d\"")).empty());
}

}  // namespace
}  // namespace sg
