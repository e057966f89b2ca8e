#include "support/checkpoint_runs.h"

#include <gtest/gtest.h>

#include <cstring>

#include "core/scene/replicas.h"
#include "core/version.h"
#include "support/scene_samples.h"
#include "support/state_compare.h"

namespace sg::test {

Scene checkpoint_hopper(const std::string& discharge, bool replicas) {
  std::string text = edited(kUnnamedHopper, "outlet_width = 0.012",
                            "outlet_width = 0.012\nsettle_time = 0.05\ndischarge = \"" + discharge + "\"");
  text += "\n[flow]\nsteady_after = 0.02\n\n[statistics]\nsample_every = 0.002\n";
  if (replicas)
    text += "\n[replicas]\nseeds = [7, 8, 9]\noutlet_width = [0.012, 0.010, 0.016]\ngrain_count = [60, 50, 70]\n";
  return load(text);
}

std::vector<Scene> scenes_of(const Scene& s) {
  return s.replicas.count > 0 ? replica_scenes(s) : std::vector<Scene>{s};
}

CheckpointRecipe test_recipe(const std::string& run_flags) {
  CheckpointRecipe r;
  r.build = sandglass_version();
  r.scene_source = "test", r.scene_text = "# test", r.run_flags = run_flags;
  return r;
}

void expect_same_run(Simulation& resumed, Simulation& whole) {
  ASSERT_EQ(resumed.steps(), whole.steps());
  for (int r = 0; r < whole.replica_count(); ++r) {
    expect_same_series(resumed.timeseries(r), whole.timeseries(r), r);
    expect_same_bits(resumed.replica_view(r), whole.replica_view(r), r);
    ASSERT_EQ(resumed.fields(r) != nullptr, whole.fields(r) != nullptr);
    if (!whole.fields(r)) continue;
    EXPECT_GT(whole.fields(r)->snapshots(), 0u);
    EXPECT_EQ(resumed.fields(r)->snapshot_weight(), whole.fields(r)->snapshot_weight());
    const std::vector<double>& a = resumed.fields(r)->sums();
    const std::vector<double>& b = whole.fields(r)->sums();
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << "replica " << r;
    EXPECT_EQ(resumed.health(r).checks(), whole.health(r).checks());
    EXPECT_EQ(resumed.health(r).energy_budget(), whole.health(r).energy_budget());
  }
}

}  // namespace sg::test
