// Closing the outlet during a discharge (the GUI's "outlet open" unticked): the gate cuts the stream like
// a knife gate, so no grain is left inside it and the run goes on stable, every grain kept (recycled).
#include <gtest/gtest.h>

#include <cmath>

#include "core/physics/wall.h"
#include "core/sim/run_summary.h"
#include "core/sim/simulation.h"
#include "support/impact_harness.h"

namespace sg {
namespace {

// Grains of `v` that overlap the closed gate of `w` (centre within a radius of the plane, inside the slot).
int grains_in_the_gate(const ParticleView& v, const Wall<double>& w) {
  int n = 0;
  for (std::size_t i = 0; i < v.count; ++i)
    n += std::abs(v.z[i] - w.origin.z) < v.radius[i] && std::abs(v.x[i] - w.origin.x) < w.slot_half_width;
  return n;
}

TEST(SimulationDischarge, ClosingTheOutletDuringTheDischargeCutsTheStreamAndStaysStable) {
  Scene s = test::load_repo_scene("tests/data/scenes/small_hopper.toml");
  s.end_time = 0.6;
  ASSERT_TRUE(s.stability.enabled);
  BackendOptions opt;
  opt.threads = 2;
  Simulation sim(s, "cpu", opt);
  sim.run_until(0.4);  // the outlet opened at 0.15 s: a stream through the slot
  ASSERT_TRUE(sim.outlet_open());
  const Wall<double>& gate = sim.scene().walls.at(sim.scene().outlet_wall);
  const int cut = grains_in_the_gate(sim.backend().host_view(), gate);
  ASSERT_GT(cut, 0) << "no grain in the slot at the moment of closing: the test shows nothing";
  sim.finish();
  const std::int64_t before = summarize_run(sim, 1, 2, {}).discharged_grains;
  int falling = 0;  // already through the outlet: they leave at the removal depth as before
  const ParticleView at_closing = sim.backend().host_view();
  for (std::size_t i = 0; i < at_closing.count; ++i) falling += at_closing.z[i] < -at_closing.radius[i];

  sim.set_outlet_open(false);
  EXPECT_FALSE(sim.outlet_open());
  EXPECT_EQ(grains_in_the_gate(sim.backend().host_view(), gate), 0);
  sim.run_until(0.402);  // a time-series row after the closing
  sim.finish();
  const std::int64_t after = summarize_run(sim, 1, 2, {}).discharged_grains;
  EXPECT_GE(after, before + cut);
  EXPECT_LE(after, before + cut + falling);

  // On to the end with the stability checks on: no InstabilityError, every grain kept, none inside the
  // closed bottom, none left below it for long.
  ASSERT_NO_THROW(sim.run_until(0.6));
  const ParticleView v = sim.backend().host_view();
  EXPECT_EQ(v.count, 500u);
  for (std::size_t i = 0; i < v.count; ++i) {
    ContactPoint<double> c;
    Wall<double> closed = gate;
    closed.slot_open = false;
    if (grain_wall_contact<double>(closed, {v.x[i], v.y[i], v.z[i]}, {0, 0, 0}, {0, 0, 0}, v.radius[i], 1.0, c))
      EXPECT_LT(c.overlap, 0.15 * v.radius[i]) << "grain " << v.id[i];
  }
}

}  // namespace
}  // namespace sg
