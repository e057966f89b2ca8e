// Stability detection through a real backend and the driver: the backend scan (CPU override and the
// base-class default agree), the energy budget, a blow-up stopping the run with the last good state.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/backend/cpu/cpu_backend.h"
#include "core/physics/timestep.h"
#include "core/sim/simulation.h"
#include "support/blow_up.h"
#include "support/cli.h"
#include "support/paths.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using test::column;

TEST(HealthScan, CpuBackendAndDefaultScanAgree) {
  const Scene s = column(20, 0.1);
  BackendOptions opt;
  opt.threads = 2;
  CpuBackend b(s, opt);
  b.advance(20000);  // the column has landed and presses on the floor
  HealthLimits lim;
  lim.walls = s.walls;
  lim.gravity = s.gravity;
  lim.max_overlap_fraction = 1e-4;  // so small that a resting contact fails it
  const HealthReport cpu = b.check_health(lim);
  const HealthReport fallback = b.Backend::check_health(lim);
  ASSERT_FALSE(cpu.ok());
  EXPECT_EQ(cpu.issue, fallback.issue);
  EXPECT_EQ(cpu.grain_id, fallback.grain_id);
  EXPECT_EQ(cpu.other_id, fallback.other_id);
  EXPECT_DOUBLE_EQ(cpu.value, fallback.value);
  EXPECT_NEAR(cpu.kinetic_energy, fallback.kinetic_energy, 1e-15);
  EXPECT_NEAR(cpu.potential_energy, fallback.potential_energy, 1e-12);
  // The lowest grain touches the floor (wall 0) and is listed first.
  const ParticleView v = b.host_view();
  EXPECT_EQ(cpu.grain_id, v.id[0]);
  EXPECT_EQ(cpu.issue, HealthIssue::WallOverlap);
  lim.max_overlap_fraction = 0.25;
  EXPECT_TRUE(b.check_health(lim).ok());
}

TEST(HealthScan, ReportsTheGrainIdOfTheFirstViolation) {
  const Scene s = column(10, 0.1);
  BackendOptions opt;
  CpuBackend b(s, opt);
  HealthLimits lim;
  lim.domain_lo = {-1, -1, -1};
  lim.domain_hi = {1, 1, 0.0226};  // grains 5 … 9 (z = 0.0275 + …) are above, grain 5 first
  const HealthReport r = b.check_health(lim);
  EXPECT_EQ(r.issue, HealthIssue::OutsideDomain);
  EXPECT_EQ(r.grain_id, 5);
  EXPECT_NEAR(r.value, 0.0275 - 0.0226, 1e-12);
}

TEST(HealthMonitor, LimitsOfAParticlesSceneCoverItsReach) {
  Scene s = column(3, 0.1);
  const HealthLimits lim = health_limits(s);
  // Fastest: a fall for end_time = 0.2 s, 1.962 m/s, × speed_factor 2.
  EXPECT_NEAR(lim.max_speed, 2 * 9.81 * 0.2, 1e-9);
  EXPECT_EQ(lim.walls.size(), 1u);
  EXPECT_LT(lim.domain_lo.z, -0.7);
  EXPECT_GT(lim.domain_hi.z, 0.8);
}

TEST(HealthMonitor, EnergyFromNowhereIsCaughtAnnouncedEnergyIsNot) {
  const Scene s = column(5, 0.1);
  Simulation sim(s, "cpu", BackendOptions{});
  sim.run_until(0.05);
  // Lifting a grain by 0.3 m without telling the monitor adds energy without a source.
  const ParticleView v = sim.backend().host_view();
  const std::vector<std::size_t> which{2};
  const std::vector<Vec3d> spot{{v.x[2], v.y[2], v.z[2] + 0.3}};
  HealthMonitor announced(s), silent(s);
  announced.check(sim.backend(), 0, 0);
  silent.check(sim.backend(), 0, 0);
  GrainSelection mover;
  mover.index = which;
  mover.centre = {{v.x[2], v.y[2], v.z[2]}};
  mover.velocity = {{v.vx[2], v.vy[2], v.vz[2]}};
  mover.spin = {{v.wx[2], v.wy[2], v.wz[2]}};
  mover.radius = {v.radius[2]};
  mover.mass = {v.mass[2]};
  announced.on_relocation(mover, spot);
  sim.backend().relocate_grains(which, spot);
  EXPECT_NO_THROW(announced.check(sim.backend(), 1, 0));
  try {
    silent.check(sim.backend(), 1, 0);
    FAIL() << "no instability reported";
  } catch (const InstabilityError& e) {
    EXPECT_EQ(e.report().issue, HealthIssue::EnergyGrowth);
    EXPECT_GT(e.report().value, e.report().limit);
    EXPECT_EQ(e.report().grain_id, e.report().fastest_id);
    EXPECT_NE(std::string(e.what()).find("energy growing without a source"), std::string::npos);
  }
}

TEST(HealthMonitor, BlowUpStopsTheRunAndKeepsTheLastGoodState) {
  // dt = 3 T_R cannot resolve a contact: the landing column explodes.
  test::expect_blow_up_keeps_a_healthy_state(column(20, 3.0), "cpu", 20, 20);
}

// The small test hopper with 50 grains at dt = 3 T_R overflows to NaN within 0.02 s; with a check every
// 0.2 s, the time-series sample that first sees the non-finite energy checks at once: the run stops as an
// instability with the last good state (the check at step 0), not as a blow-up with the checks off.
TEST(HealthMonitor, ABlowUpBetweenTwoChecksStopsAtTheSampleThatSeesIt) {
  std::string text = test::read_text(test::source_dir() + "/tests/data/scenes/small_hopper.toml");
  text = test::edited(text, "dt_fraction = 0.2", "dt_fraction = 3\nallow_unsafe_dt = true");
  text = test::edited(text, "count = 500", "count = 50");
  Scene s = test::load(text + "\n[stability]\ncheck_every = 0.2\n");
  Simulation sim(s, "cpu", BackendOptions{});
  try {
    sim.run_until(0.2);
    FAIL() << "the run did not stop";
  } catch (const InstabilityError& e) {
    const std::uint64_t check_steps = std::llround(0.2 / s.dt), sample_steps = std::llround(0.005 / s.dt);
    std::printf("stopped at step %llu (checks every %llu steps, samples every %llu)\n",
                static_cast<unsigned long long>(e.report().step), static_cast<unsigned long long>(check_steps),
                static_cast<unsigned long long>(sample_steps));
    EXPECT_LT(e.report().step, check_steps);
    EXPECT_EQ(e.last_good_step(), 0u);
    EXPECT_NE(e.report().issue, HealthIssue::None);
    const ParticleView good = sim.backend().checkpoint_view();
    ASSERT_EQ(good.count, 50u);
    EXPECT_TRUE(scan_health(good, NeighborList{}, health_limits(s), 1).ok());
  }
}

TEST(HealthMonitor, DisabledChecksNeverStopARun) {
  Scene s = column(20, 3.0);
  s.stability.enabled = false;
  Simulation sim(s, "cpu", BackendOptions{});
  EXPECT_NO_THROW(sim.run_until(0.01));
  EXPECT_EQ(sim.health().checks(), 0u);
}

}  // namespace
}  // namespace sg
