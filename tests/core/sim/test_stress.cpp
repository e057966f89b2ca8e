// Stress tests (issue 7): dt up to blow-up, grains fired at walls, dense starts, a long undamped packing.
// Random extreme scenes are in test_stress_random.cpp. Filter: --gtest_filter='Stress*'.
#include <gtest/gtest.h>

#include <memory>

#include <cmath>
#include <cstdio>

#include "core/physics/timestep.h"
#include "core/sim/simulation.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

constexpr double kR = 0.002, kRho = 2500, kE = 5e7, kNu = 0.3;  // glass of the default hopper, m, kg/m³, Pa

Scene base_scene(double restitution, double friction) {
  Scene s;
  s.name = "stress";
  s.type = Scene::Type::Particles;
  s.materials.push_back(Material{"glass", kE, kNu, kRho, restitution, friction, false});
  s.materials.push_back(Material{"wall", 0, 0, 0, restitution, friction, true});
  s.pair_restitution.assign(4, restitution);
  s.pair_friction.assign(4, friction);
  return s;
}

Wall<double> plane(Vec3d point, Vec3d normal) {
  Wall<double> w;
  w.kind = WallKind::Plane, w.origin = point, w.normal = normal, w.material = 1;
  return w;
}

// A column of n grains dropped 1 mm apart onto a floor.
Scene falling_column(int n, double dt_fraction) {
  Scene s = base_scene(0.5, 0.5);
  s.walls.push_back(plane({0, 0, 0}, {0, 0, 1}));
  for (int k = 0; k < n; ++k) {
    ExplicitGrain g;
    g.radius = kR;
    g.position = {0.0002 * k, 0, kR + 0.001 + (2 * kR + 0.001) * k};
    s.grains.push_back(g);
  }
  s.dt = dt_fraction * rayleigh_time(kR, kRho, kE, kNu);
  s.end_time = 0.15;
  s.stability.check_every = 10 * s.dt;
  return s;
}

// dt swept as a fraction of T_R until the run blows up: every dt up to the refusal limit 0.5 T_R runs
// healthy, and the blow-up is detected (the threshold is printed).
TEST(StressDtSweep, HealthyUpToHalfTRAndDetectedBeyond) {
  double threshold = -1;
  for (double f : {0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.4, 2.0, 3.0, 4.0}) {
    Simulation sim(falling_column(10, f), "cpu", BackendOptions{1, "", true});
    try {
      sim.run_until(0.15);
      sim.finish();
    } catch (const InstabilityError& e) {
      if (threshold < 0) threshold = f;
      std::printf("dt = %.2f T_R: %s\n", f, e.what());
      continue;
    }
    EXPECT_LT(threshold, 0) << "dt = " << f << " T_R ran healthy after " << threshold << " T_R failed";
  }
  std::printf("blow-up threshold of the landing column: first failure at dt = %.2f T_R\n", threshold);
  RecordProperty("blow_up_dt_over_TR", std::to_string(threshold));
  EXPECT_GT(threshold, 0.5);  // healthy up to the refusal limit
  EXPECT_LE(threshold, 4.0);  // and detection fires
}

// One grain fired at a wall at v = fraction × d/dt, stiff (steel-like) or soft; the wall is a plane or a
// plate (rectangle) under it. It must come back up (bounce), or the run must stop on a detected
// violation; it must never end up behind the wall unnoticed.
TEST(StressWalls, GrainsFiredAtWallsBounceOrAreStopped) {
  for (bool rectangle : {false, true})
    for (double fraction : {0.01, 0.05, 0.1, 0.2, 0.3, 0.5}) {
      Scene s = base_scene(0.5, 0.3);
      s.gravity = {0, 0, 0};
      Wall<double> w = plane({0, 0, 0}, {0, 0, 1});
      if (rectangle) w.kind = WallKind::Rectangle, w.half_u = w.half_v = 0.05;
      s.walls.push_back(w);
      s.dt = 0.1 * rayleigh_time(kR, kRho, kE, kNu);
      const double speed = fraction * 2 * kR / s.dt;
      ExplicitGrain g;
      g.radius = kR;
      g.position = {0, 0, kR + 0.6 * speed * s.dt};  // reaches the wall within the first step
      g.velocity = {0, 0, -speed};
      s.grains.push_back(g);
      s.end_time = 400 * s.dt;
      s.stability.check_every = s.dt;  // every step: a crossing is caught before it completes
      // From 0.25 d/dt (half a radius per step: fast enough to step over a contact) the first check, in
      // the constructor, stops the run at step 0 with the grain where it started.
      std::unique_ptr<Simulation> sim;
      bool stopped = false;
      try {
        sim = std::make_unique<Simulation>(s, "cpu", BackendOptions{1, "", true});
        sim->run_until(s.end_time);
      } catch (const InstabilityError& e) {
        stopped = true;
        std::printf("%s at %.2f d/dt (%.3g m/s): stopped: %s\n", rectangle ? "plate" : "plane", fraction, speed,
                    e.what());
        EXPECT_TRUE(sim || fraction >= 0.25) << fraction << " d/dt: stopped at step 0 below the tunnelling speed";
      }
      ParticleState initial;
      initial.resize(1);
      initial.z[0] = g.position.z, initial.vz[0] = g.velocity.z;
      const ParticleView v = !sim      ? make_host_view(initial)
                             : stopped ? sim->backend().checkpoint_view()
                                       : sim->backend().host_view();
      EXPECT_GT(v.z[0], 0.0) << (rectangle ? "plate" : "plane") << " at " << fraction << " d/dt: behind the wall";
      if (!stopped) {
        EXPECT_GT(v.vz[0], 0.0) << fraction << " d/dt: did not bounce";
        std::printf("%s at %.2f d/dt (%.3g m/s): bounced at %.3g m/s\n", rectangle ? "plate" : "plane", fraction, speed,
                    v.vz[0]);
      }
      // Without the checks the plane, being one-sided, still returns the grain whatever the speed.
      if (rectangle) continue;
      s.stability.enabled = false;
      Simulation unchecked(s, "cpu", BackendOptions{1, "", true});
      unchecked.run_until(s.end_time);
      const ParticleView u = unchecked.backend().host_view();
      EXPECT_GT(u.z[0], 0.0) << "plane at " << fraction << " d/dt, unchecked: behind the wall";
      EXPECT_GT(u.vz[0], 0.0) << "plane at " << fraction << " d/dt, unchecked: did not bounce";
      std::printf("plane at %.2f d/dt unchecked: bounced at %.3g m/s\n", fraction, u.vz[0]);
    }
}

// Dense starts: explicit grains that overlap by 0.5 % … 5 % of d are refused at load, naming the grains.
TEST(StressDensePacking, OverlappingStartsAreRefusedAtLoad) {
  for (double overlap : {0.005, 0.01, 0.05}) {
    std::string text = test::kParticles;
    const double x = 0.01 * (1 - overlap);  // r = 5 mm: centres 2r(1 − overlap) apart
    text = test::edited(text, "position = [0.02, 0.0, 0.01]", "position = [" + std::to_string(x) + ", 0.0, 0.01]");
    const auto errors = test::load_errors(text);
    ASSERT_EQ(errors.size(), 1u) << test::listed(errors);
    EXPECT_NE(errors[0].find("particles[1].position: overlaps particles[0]"), std::string::npos) << errors[0];
    EXPECT_NE(errors[0].find("explicit grains must start apart"), std::string::npos) << errors[0];
  }
}

// A packing without damping (e = 1, μ = 0) resting on a floor in a box under gravity: it never settles
// but its energy E_kin + E_pot must stay below its start value (contacts only store it) and must not
// drift: the mean over the last tenth differs from the mean over the second tenth by < 1e-3 of E_pot's
// range (the packing's weight × its height); its highest E exceeds E(0) by < 1e-3 of that range. The stability checks run throughout with a 1e-3 energy tolerance.
TEST(StressSettled, UndampedPackingKeepsItsEnergyForAMillionSteps) {
  Scene s = base_scene(1.0, 0.0);
  const double d = 2 * kR, side = 3 * d;
  s.walls = {plane({0, 0, 0}, {0, 0, 1}), plane({0, 0, 0}, {1, 0, 0}), plane({side, 0, 0}, {-1, 0, 0}),
             plane({0, 0, 0}, {0, 1, 0}), plane({0, side, 0}, {0, -1, 0})};
  for (int k = 0; k < 27; ++k) {
    ExplicitGrain g;
    g.radius = kR;
    g.position = {kR + d * (k % 3), kR + d * ((k / 3) % 3), kR + d * (k / 9)};  // touching, no overlap
    s.grains.push_back(g);
  }
  s.dt = 0.2 * rayleigh_time(kR, kRho, kE, kNu);
  const long steps = 1000000;
  s.end_time = steps * s.dt;
  s.stability.energy_tolerance = 1e-3;
  s.stability.check_every = 1000 * s.dt;
  Simulation sim(s, "cpu", BackendOptions{1, "", true});
  const double e0 = sim.health().last_energy();
  std::vector<double> energy;  // one per check, J
  const int windows = 1000;
  for (int k = 1; k <= windows; ++k) {
    sim.run_until(s.end_time * k / windows);
    energy.push_back(sim.health().last_energy());
  }
  auto mean = [&](int from, int to) {
    double m = 0;
    for (int k = from; k < to; ++k) m += energy[k];
    return m / (to - from);
  };
  const double range = 27 * (kRho * 4.0 / 3.0 * M_PI * kR * kR * kR) * 9.81 * 3 * d;  // E_pot of the packing's height
  const double drift = (mean(9 * windows / 10, windows) - mean(windows / 10, 2 * windows / 10)) / range;
  double highest = 0;
  for (double e : energy) highest = std::max(highest, e);
  // (E is measured from the bottom of the domain box, far below: compare differences with the range.)
  const double rise = (highest - e0) / range;
  std::printf("undamped packing, %ld steps: highest E above E(0) by %.3g, drift of the mean %.3g (of E_pot range)\n",
              steps, rise, drift);
  EXPECT_LE(rise, 1e-3);
  EXPECT_LT(std::abs(drift), 1e-3);
}

}  // namespace
}  // namespace sg
