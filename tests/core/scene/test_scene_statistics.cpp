// The [statistics] section: defaults, values read, and refused values.
#include <gtest/gtest.h>

#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

const std::string kStats = kNamedHopper + R"(
[statistics]
sample_every = 0.004
cell_size = 2.0
epsilons = [0.05, 0.3]
epsilon = 0.1
level = 0.4
height = 0.05
min_samples = 5
)";
// The same with the velocity arch's level (a separate sample: "level =" must stay unique in kStats).
const std::string kStatsAccel = kStats + "acceleration_level = 0.3\n";

TEST(SceneStatistics, DefaultsAndValuesRead) {
  const Scene d = load(kNamedHopper);
  EXPECT_TRUE(d.statistics.enabled);
  EXPECT_DOUBLE_EQ(d.statistics.sample_every, 0.002);
  EXPECT_DOUBLE_EQ(d.statistics.level, 0.5);
  EXPECT_DOUBLE_EQ(d.statistics.acceleration_level, 0.5);
  EXPECT_EQ(d.statistics.epsilons, (std::vector<double>{0.05, 0.1, 0.2}));
  const Scene s = load(kStats);
  EXPECT_DOUBLE_EQ(s.statistics.sample_every, 0.004);
  EXPECT_DOUBLE_EQ(s.statistics.cell_size, 2.0);
  EXPECT_EQ(s.statistics.epsilons, (std::vector<double>{0.05, 0.3, 0.1}));  // the arch's ε is added
  EXPECT_DOUBLE_EQ(s.statistics.level, 0.4);
  EXPECT_DOUBLE_EQ(s.statistics.height, 0.05);
  EXPECT_DOUBLE_EQ(s.statistics.min_samples, 5);
  EXPECT_DOUBLE_EQ(s.statistics.acceleration_level, 0.5);
  EXPECT_DOUBLE_EQ(load(kStatsAccel).statistics.acceleration_level, 0.3);
}

TEST(SceneStatistics, RefusesBadValues) {
  EXPECT_TRUE(rejected(edited(kStats, "level = 0.4", "level = 1.5"), line_of(edited(kStats, "level = 0.4", "level = 1.5"), "level ="),
                       "statistics.level", {"must be in (0, 1)"}));
  const std::string eps = edited(kStats, "epsilons = [0.05, 0.3]", "epsilons = [0.05, \"x\"]");
  EXPECT_TRUE(rejected(eps, line_of(eps, "epsilons ="), "statistics.epsilons", {"array of finite numbers"}));
  const std::string cell = edited(kStats, "cell_size = 2.0", "cell_size = 0.1");
  EXPECT_TRUE(rejected(cell, line_of(cell, "cell_size ="), "statistics.cell_size", {"[0.25, 20]"}));
  const std::string accel = edited(kStatsAccel, "acceleration_level = 0.3", "acceleration_level = 1.0");
  EXPECT_TRUE(rejected(accel, line_of(accel, "acceleration_level ="), "statistics.acceleration_level", {"(0, 1)"}));
  const std::string typo = edited(kStats, "min_samples = 5", "min_sample = 5");
  EXPECT_TRUE(rejected(typo, line_of(typo, "min_sample ="), "statistics.min_sample", {"did you mean \"min_samples\""}));
}

}  // namespace
}  // namespace sg
