// The [stability] section: defaults, values read, and refused values.
#include <gtest/gtest.h>

#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

const std::string kStability = kNamedHopper + R"(
[stability]
enabled = true
check_every = 0.002
max_overlap = 0.1
domain_margin = 2.0
speed_factor = 3.0
energy_tolerance = 0.01
)";

TEST(SceneStability, DefaultsAndValuesRead) {
  const Scene d = load(kNamedHopper);
  EXPECT_TRUE(d.stability.enabled);
  EXPECT_DOUBLE_EQ(d.stability.check_every, 1e-3);
  EXPECT_DOUBLE_EQ(d.stability.max_overlap, 0.25);
  const Scene s = load(kStability);
  EXPECT_DOUBLE_EQ(s.stability.check_every, 0.002);
  EXPECT_DOUBLE_EQ(s.stability.max_overlap, 0.1);
  EXPECT_DOUBLE_EQ(s.stability.domain_margin, 2.0);
  EXPECT_DOUBLE_EQ(s.stability.speed_factor, 3.0);
  EXPECT_DOUBLE_EQ(s.stability.energy_tolerance, 0.01);
}

TEST(SceneStability, RefusedValuesNameKeyAndRange) {
  struct Bad { std::string from, to, key, says; };
  for (const Bad& b : {Bad{"check_every = 0.002", "check_every = 0.0", "stability.check_every", "> 0 s"},
                       Bad{"max_overlap = 0.1", "max_overlap = 1.5", "stability.max_overlap", "(0, 1]"},
                       Bad{"domain_margin = 2.0", "domain_margin = -1.0", "stability.domain_margin", "≥ 0"},
                       Bad{"speed_factor = 3.0", "speed_factor = 0.5", "stability.speed_factor", "≥ 1"},
                       Bad{"energy_tolerance = 0.01", "energy_tolerance = 0.0", "stability.energy_tolerance", "> 0"},
                       Bad{"enabled = true", "enabeld = true", "stability.enabeld", "enabled"}}) {
    const std::string text = edited(kStability, b.from, b.to);
    EXPECT_TRUE(rejected(text, line_of(text, b.to), b.key, {b.says})) << b.to;
  }
}

}  // namespace
}  // namespace sg
