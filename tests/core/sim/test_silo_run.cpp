// A short silo run: grains rained into the cylinder settle, the round outlet opens, the silo discharges
// through it (with recycling), and no grain leaves the cylinder or passes the bottom outside the hole.
#include <gtest/gtest.h>

#include <cmath>

#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"
#include "support/impact_harness.h"

namespace sg {
namespace {

TEST(SiloRun, DischargesThroughTheRoundOutletOnly) {
  Scene s = test::load_repo_scene("tests/data/scenes/small_silo.toml");
  ASSERT_TRUE(s.hopper && s.hopper->shape == HopperSpec::Shape::Cylinder);
  ASSERT_EQ(s.walls.size(), 2u);
  BackendOptions opt;
  opt.threads = 2;
  Simulation sim(s, "cpu", opt);
  const double radius = 0.5 * s.hopper->width, hole = 0.5 * s.hopper->outlet_width;
  for (double t = 0.01; t <= s.end_time + 1e-9; t += 0.01) {
    sim.run_until(t);
    const ParticleView v = sim.backend().host_view();
    ASSERT_EQ(v.count, 600u);
    for (std::size_t i = 0; i < v.count; ++i) {
      const double rho = std::hypot(v.x[i], v.y[i]);
      ASSERT_LT(rho, radius - 0.85 * v.radius[i]) << "grain " << v.id[i] << " in the cylinder wall at t = " << t;
      if (v.z[i] < 0 && v.z[i] > -v.radius[i])
        ASSERT_LT(rho, hole) << "grain " << v.id[i] << " through the bottom outside the outlet at t = " << t;
    }
  }
  sim.finish();
  const RunSummary r = summarize_run(sim, 1.0, 2, {});
  EXPECT_GT(r.discharged_grains, 50);
  ASSERT_TRUE(r.flow_rate.valid) << r.flow_rate.note;
  EXPECT_GT(r.flow_rate.rate, 0.0);
  for (const auto& row : sim.timeseries())
    if (row.time < s.hopper->settle_time) EXPECT_EQ(row.discharged_grains, 0);
}

}  // namespace
}  // namespace sg
