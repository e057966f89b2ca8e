#include "support/blow_up.h"

#include <gtest/gtest.h>

#include "core/backend/health.h"
#include "core/physics/timestep.h"
#include "core/neighbor/neighbor_list.h"
#include "core/sim/health_monitor.h"
#include "core/sim/simulation.h"

namespace sg::test {

Scene column(int n, double dt_fraction) {
  Scene s;
  s.name = "column";
  s.type = Scene::Type::Particles;
  s.materials.push_back(Material{"glass", 5e7, 0.3, 2500, 0.5, 0.5, false});
  s.materials.push_back(Material{"floor", 0, 0, 0, 0.5, 0.5, true});
  s.pair_restitution.assign(4, 0.5);
  s.pair_friction.assign(4, 0.5);
  Wall<double> floor;
  floor.material = 1;
  s.walls.push_back(floor);
  for (int k = 0; k < n; ++k) {
    ExplicitGrain g;
    g.radius = 0.002;
    g.position = {0.0001 * k, 0, 0.0025 + 0.005 * k};
    s.grains.push_back(g);
  }
  s.dt = dt_fraction * rayleigh_time(0.002, 2500, 5e7, 0.3);
  s.end_time = 0.2;
  return s;
}

void expect_blow_up_keeps_a_healthy_state(Scene s, const std::string& backend, std::uint64_t check_steps,
                                          std::size_t grains) {
  s.stability.check_every = static_cast<double>(check_steps) * s.dt;
  Simulation sim(s, backend, BackendOptions{});
  try {
    sim.run_until(s.end_time);
    FAIL() << "the run did not stop";
  } catch (const InstabilityError& e) {
    const HealthReport& r = e.report();
    EXPECT_NE(r.issue, HealthIssue::None);
    EXPECT_GE(r.grain_id, 0);
    EXPECT_GT(r.step, e.last_good_step());
    // Stopped at the first check after the blow-up, or at a time-series sample before it that saw it.
    EXPECT_LE(r.step - e.last_good_step(), check_steps);
    const std::string what = e.what();
    EXPECT_NE(what.find("step " + std::to_string(r.step)), std::string::npos) << what;
    EXPECT_NE(what.find("grain id " + std::to_string(r.grain_id)), std::string::npos) << what;
    // The checkpoint is a healthy state: it passes the same checks.
    const ParticleView good = sim.backend().checkpoint_view();
    ASSERT_EQ(good.count, grains);
    const HealthLimits lim = health_limits(s);
    const NeighborList none;
    EXPECT_TRUE(scan_health(good, none, lim, 1).ok());
  }
}

}  // namespace sg::test
