// The [replicas] table and the replicas' scenes: values read, refused values, --replicas N, and each
// replica's scene (its seed's fill, outlet and grain count).
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/scene/hopper_builder.h"
#include "core/scene/replicas.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

const std::string kReplicas = kNamedHopper + R"(
[replicas]
count = 3
seeds = [11, 12, 13]
outlet_width = [0.010, 0.012, 0.016]
grain_count = [50, 60, 70]
)";

TEST(SceneReplicas, ValuesRead) {
  const Scene s = load(kReplicas);
  EXPECT_EQ(s.replicas.count, 3);
  EXPECT_EQ(s.replicas.seeds, (std::vector<std::uint64_t>{11, 12, 13}));
  EXPECT_EQ(s.replicas.outlet_width, (std::vector<double>{0.010, 0.012, 0.016}));
  EXPECT_EQ(s.replicas.grain_count, (std::vector<int>{50, 60, 70}));
  EXPECT_EQ(load(kNamedHopper).replicas.count, 0) << "no table: a run of the scene alone";
  // The count may come from the lists alone.
  const Scene n = load(edited(kReplicas, "count = 3\n", ""));
  EXPECT_EQ(n.replicas.count, 3);
  const Scene c = load(kNamedHopper + "\n[replicas]\ncount = 5\n");
  EXPECT_EQ(c.replicas.count, 5);
  EXPECT_TRUE(c.replicas.seeds.empty());
}

TEST(SceneReplicas, RefusedValuesNameKeyAndRange) {
  struct Bad {
    std::string from, to, key, says;
  };
  for (const Bad& b :
       {Bad{"count = 3", "count = 0", "replicas.count", "[1, 65536]"},
        Bad{"seeds = [11, 12, 13]", "seeds = [11, 12]", "replicas.seeds", "one per replica (3)"},
        Bad{"seeds = [11, 12, 13]", "seeds = [11, -1, 13]", "replicas.seeds", "≥ 0"},
        Bad{"seeds = [11, 12, 13]", "seeds = [11, 1.5, 13]", "replicas.seeds", "whole numbers"},
        Bad{"outlet_width = [0.010, 0.012, 0.016]", "outlet_width = [0.010, 0.05, 0.016]", "replicas.outlet_width",
            "smaller than the hopper.width"},
        Bad{"grain_count = [50, 60, 70]", "grain_count = [50, 0, 70]", "replicas.grain_count", "[1, 2e8]"},
        Bad{"count = 3", "cuont = 3", "replicas.cuont", "count"}}) {
    const std::string text = edited(kReplicas, b.from, b.to);
    EXPECT_TRUE(rejected(text, line_of(text, b.to), b.key, {b.says})) << b.to;
  }
  const std::string empty = kNamedHopper + "\n[replicas]\n";
  EXPECT_TRUE(rejected(empty, line_of(empty, "[replicas]"), "replicas.count", {"missing"}));
  const std::string particles = kParticles + "\n[replicas]\ncount = 2\n";
  EXPECT_TRUE(rejected(particles, line_of(particles, "count = 2"), "replicas.count", {"hopper and silo scenes"}));
}

TEST(SceneReplicas, EachReplicaHasItsSeedOutletAndGrainCount) {
  const Scene s = load(kReplicas);
  const std::vector<Scene> r = replica_scenes(s);
  ASSERT_EQ(r.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r[k].seed, s.replicas.seeds[k]);
    EXPECT_EQ(r[k].replicas.count, 0) << "each replica is a scene alone";
    EXPECT_EQ(r[k].hopper->outlet_width, s.replicas.outlet_width[k]);
    EXPECT_EQ(r[k].walls[r[k].outlet_wall].slot_half_width, 0.5 * s.replicas.outlet_width[k]);
    EXPECT_EQ(static_cast<int>(r[k].grains.size()), s.replicas.grain_count[k]);
    // Its fill is the one its seed gives alone.
    Scene alone = s;
    alone.hopper->grain_count = s.replicas.grain_count[k];
    double top = 0;
    ASSERT_TRUE(refill_hopper(alone, s.replicas.seeds[k], top));
    ASSERT_EQ(alone.grains.size(), r[k].grains.size());
    for (std::size_t i = 0; i < alone.grains.size(); ++i) EXPECT_EQ(alone.grains[i].position, r[k].grains[i].position);
  }
  // Default seeds: scene.seed + r, and replica 0 is the scene as loaded.
  const Scene d = load(kNamedHopper + "\n[replicas]\ncount = 2\n");
  const std::vector<Scene> dr = replica_scenes(d);
  EXPECT_EQ(dr[0].seed, d.seed);
  EXPECT_EQ(dr[1].seed, d.seed + 1);
  ASSERT_EQ(dr[0].grains.size(), d.grains.size());
  for (std::size_t i = 0; i < d.grains.size(); ++i) EXPECT_EQ(dr[0].grains[i].position, d.grains[i].position);
  EXPECT_NE(dr[1].grains[0].position, d.grains[0].position);
  EXPECT_EQ(replica_scenes(load(kNamedHopper)).size(), 1u);
}

TEST(SceneReplicas, AFillThatDoesNotFitNamesTheReplica) {
  const Scene s = load(edited(kReplicas, "grain_count = [50, 60, 70]", "grain_count = [50, 60, 9000]"));
  try {
    replica_scenes(s);
    FAIL() << "a fill far above the hopper was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scene.toml:"), std::string::npos) << what;
    EXPECT_NE(what.find("replica 2"), std::string::npos) << what;
    EXPECT_NE(what.find("replicas.grain_count[2]"), std::string::npos) << what;
  }
}

TEST(SceneReplicas, ReplicasFlagSetsTheCountOrSaysWhatDisagrees) {
  Scene s = load(kNamedHopper);
  set_replica_count(s, 4);
  EXPECT_EQ(s.replicas.count, 4);
  EXPECT_EQ(replica_scenes(s).size(), 4u);
  Scene listed = load(kReplicas);
  try {
    set_replica_count(listed, 4);
    FAIL() << "4 replicas of lists of 3 were accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--replicas 4"), std::string::npos) << what;
    EXPECT_NE(what.find("has 3 entries"), std::string::npos) << what;
  }
  Scene particles = load(kParticles);
  EXPECT_THROW(set_replica_count(particles, 2), std::runtime_error);
  EXPECT_THROW(set_replica_count(s, 0), std::runtime_error);
}

}  // namespace
}  // namespace sg
