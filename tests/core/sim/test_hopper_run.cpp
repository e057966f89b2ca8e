// A short hopper run end to end through the simulation driver: settle, open, discharge with recycling.
#include <gtest/gtest.h>

#include <cmath>

#include "core/physics/wall.h"
#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"
#include "support/impact_harness.h"
#include "support/state_compare.h"
#include "support/switch_runs.h"

namespace sg {
namespace {

TEST(HopperRun, DischargesAtASteadyPositiveRateAndNoGrainEntersAWall) {
  Scene s = test::load_repo_scene("tests/data/scenes/small_hopper.toml");
  s.end_time = 0.75;
  BackendOptions opt;
  opt.threads = 2;
  Simulation sim(s, "cpu", opt);
  const HopperSpec& h = *s.hopper;
  int below_outlet_seen = 0;
  // Check the geometry every 10 ms of simulated time.
  for (double t = 0.01; t <= s.end_time + 1e-9; t += 0.01) {
    sim.run_until(t);
    const ParticleView v = sim.backend().host_view();
    ASSERT_EQ(v.count, 500u);  // recycling keeps every grain
    for (std::size_t i = 0; i < v.count; ++i) {
      const double r = v.radius[i];
      const Vec3d x{v.x[i], v.y[i], v.z[i]};
      // No grain sinks into a wall: overlaps stay below 15 % of the radius (impacts reach ~6 %).
      for (const auto& w : sim.scene().walls) {
        Wall<double> now = w;
        now.slot_open = sim.outlet_open_time() >= 0 && now.slot_half_width > 0;
        ContactPoint<double> c;
        if (grain_wall_contact<double>(now, x, {0, 0, 0}, {0, 0, 0}, r, 1.0, c))
          ASSERT_LT(c.overlap, 0.15 * r) << "grain " << v.id[i] << " inside a wall at t = " << t;
      }
      // Below the bottom only through the outlet: a centre under the plate lies within the slot,
      // unless the grain has already dropped clear of the plate.
      if (x.z < 0) {
        if (x.z > -r)
          ASSERT_LT(std::abs(x.x), 0.5 * h.outlet_width) << "grain " << v.id[i] << " below the bottom at t = " << t;
        ++below_outlet_seen;
      }
      ASSERT_GT(x.z, -h.removal_depth - 0.01) << "grain " << v.id[i] << " was not recycled";
      // Recycled grains go in just below the top of the walls, never above (the band must not climb).
      ASSERT_LT(x.z, h.height + r) << "grain " << v.id[i] << " above the hopper at t = " << t;
    }
  }
  EXPECT_GT(below_outlet_seen, 0);
  const RunSummary r = summarize_run(sim, 1.0, 2, {});
  ASSERT_TRUE(r.flow_rate.valid) << r.flow_rate.note;
  EXPECT_GT(r.discharged_grains, 100);
  EXPECT_GT(r.flow_rate.rate, 0.0);
  EXPECT_LT(r.flow_rate.uncertainty, 0.25 * r.flow_rate.rate);
  // Roughly steady: the rate in each half of the window agrees with the whole within 35 %.
  const double mid = 0.5 * (r.flow_rate.window_start + r.flow_rate.window_end);
  std::vector<double> t, m;
  for (const auto& row : sim.timeseries()) t.push_back(row.time), m.push_back(row.discharged_mass);
  const auto first = estimate_flow_rate(t, m, r.flow_rate.window_start, mid);
  const auto second = estimate_flow_rate(t, m, mid, r.flow_rate.window_end);
  EXPECT_NEAR(first.rate / r.flow_rate.rate, 1.0, 0.35);
  EXPECT_NEAR(second.rate / r.flow_rate.rate, 1.0, 0.35);
  // Before the outlet opened nothing left.
  for (const auto& row : sim.timeseries())
    if (row.time < h.settle_time) EXPECT_EQ(row.discharged_grains, 0);
}

TEST(HopperRun, DeletionEmptiesTheHopper) {
  Scene s = test::load_repo_scene("tests/data/scenes/small_hopper.toml");
  s.hopper->discharge = HopperSpec::Discharge::Delete;
  s.end_time = 0.5;
  BackendOptions opt;
  opt.threads = 2;
  Simulation sim(s, "cpu", opt);
  sim.run_until(s.end_time);
  sim.finish();  // a time-series row for the final step
  const auto& last = sim.timeseries().back();
  EXPECT_EQ(static_cast<std::int64_t>(sim.backend().host_view().count) + last.discharged_grains, 500);
  EXPECT_GT(last.discharged_grains, 50);
}

// Recycling switched off between steps (the GUI's command) is a switch of the run, not of the scene: the
// Scene the simulation holds still says "recycle", while the run deletes what discharges, step for step
// as the same scene with hopper.discharge = "delete" does.
TEST(HopperRun, RecyclingSwitchChangesTheRunNotTheScene) {
  Scene s = test::load_repo_scene("tests/data/scenes/small_hopper.toml");
  ASSERT_EQ(s.hopper->discharge, HopperSpec::Discharge::Recycle);
  s.end_time = 0.5;
  BackendOptions opt;
  opt.threads = 2;
  Simulation switched(s, "cpu", opt);
  EXPECT_TRUE(switched.recycling());
  switched.set_recycling(false);
  EXPECT_FALSE(switched.recycling());
  switched.run_until(s.end_time);
  switched.finish();
  EXPECT_EQ(switched.scene().hopper->discharge, HopperSpec::Discharge::Recycle);
  EXPECT_EQ(switched.scene().hopper->settle_time, s.hopper->settle_time);

  Scene deleting = s;
  deleting.hopper->discharge = HopperSpec::Discharge::Delete;
  Simulation reference(deleting, "cpu", opt);
  reference.run_until(s.end_time);
  reference.finish();
  const auto& last = switched.timeseries().back();
  EXPECT_GT(last.discharged_grains, 50);
  EXPECT_EQ(static_cast<std::int64_t>(switched.backend().host_view().count) + last.discharged_grains, 500);
  EXPECT_EQ(last.discharged_grains, reference.timeseries().back().discharged_grains);
  EXPECT_TRUE(test::same_values(switched.backend().host_view(), reference.backend().host_view()));
  // The summary ends the flow-rate window as for a deleting run (when the hopper is three-quarters empty).
  EXPECT_EQ(summarize_run(switched, 1.0, 2, {}).flow_rate.window_end,
            summarize_run(reference, 1.0, 2, {}).flow_rate.window_end);
}

// Statistics and the stability checks only look: switched off, the run is the same bit for bit.
TEST(HopperRun, StatisticsAndChecksLeaveTheTrajectoryAlone) {
  EXPECT_TRUE(test::switches_leave_the_trajectory_alone(test::load_repo_scene("tests/data/scenes/small_hopper.toml"),
                                                        "cpu"));
}

}  // namespace
}  // namespace sg
