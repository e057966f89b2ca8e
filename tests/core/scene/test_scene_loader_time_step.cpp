// The time step the scene loader sets: the Rayleigh time of the smallest grain, dt or dt_fraction, and
// the expected impact speed (docs/scenes.md is the reference).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/scene/scene_loader.h"
#include "core/scene/time_step.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

using namespace test;

constexpr double kPi = 3.14159265358979323846;

TEST(SceneLoader, RayleighTimeOfGlassGrains) {
  // T_R = π R √(ρ/G) / (0.1631 ν + 0.8766), G = E / (2 (1 + ν)); glass E = 50 MPa, ν = 0.3,
  // ρ = 2500 kg/m³, R = 2 mm.
  const double R = 0.002, rho = 2500, E = 5e7, nu = 0.3;
  const double G = E / (2 * (1 + nu));
  const double t_r = kPi * R * std::sqrt(rho / G) / (0.1631 * nu + 0.8766);
  EXPECT_NEAR(t_r, 7.74036e-5, 1e-10);

  const Scene s = load(kUnnamedHopper);
  const TimeStepReport rep = compute_time_step(s);
  EXPECT_NEAR(rep.rayleigh_time, t_r, 1e-12 * t_r);
  EXPECT_NEAR(s.dt, 0.1 * t_r, 1e-12 * t_r);  // dt = dt_fraction × T_R
  EXPECT_DOUBLE_EQ(s.dt_fraction, 0.1);
  EXPECT_NEAR(rep.dt_over_rayleigh, 0.1, 1e-12);
}

TEST(SceneLoader, RayleighTimeUsesTheSmallestGrain) {
  const Scene s = load(edited(kUnnamedHopper, "diameter = 0.004",
                              "distribution = \"uniform\"\nmin_diameter = 0.002\nmax_diameter = 0.004"));
  const double G = 5e7 / 2.6;
  const double t_r = kPi * 0.001 * std::sqrt(2500 / G) / (0.1631 * 0.3 + 0.8766);
  EXPECT_NEAR(compute_time_step(s).rayleigh_time, t_r, 1e-12 * t_r);
  EXPECT_NEAR(s.dt, 0.1 * t_r, 1e-12 * t_r);
}

TEST(SceneLoader, AbsoluteDtIsKept) {
  const Scene s = load(kMinimalParticles);
  EXPECT_DOUBLE_EQ(s.dt, 1e-6);
  EXPECT_EQ(s.dt_fraction, 0.0);
  // Steel, R = 5 mm: T_R = 5.4217 µs.
  EXPECT_NEAR(compute_time_step(s).rayleigh_time, 5.4217e-6, 1e-9);
}

TEST(SceneLoader, ImpactSpeedOfAHopperIsFreeFallFromItsTop) {
  const Scene s = load(kUnnamedHopper);
  const TimeStepReport rep = compute_time_step(s);
  EXPECT_NEAR(rep.impact_speed, std::sqrt(2 * 9.81 * 0.1), 1e-12);
  EXPECT_GT(rep.contact_time, 0.0);
}

TEST(SceneLoader, ImpactSpeedOfParticlesIsTwiceTheFastestOrTheirFreeFall) {
  // Fastest grain 1.5 m/s → 3 m/s; the 0.2 m height span gives √(2 g 0.2) ≈ 1.98 m/s.
  const std::string two = kMinimalParticles + R"(
[[particles]]
position = [0.0, 0.0, 0.21]
velocity = [0.0, 1.5, 0.0]
radius = 0.005
material = "steel"
)";
  EXPECT_NEAR(compute_time_step(load(two)).impact_speed, 3.0, 1e-12);
  const std::string slow = edited(two, "velocity = [0.0, 1.5, 0.0]", "velocity = [0.0, 0.5, 0.0]");
  EXPECT_NEAR(compute_time_step(load(slow)).impact_speed, std::sqrt(2 * 9.81 * 0.2), 1e-12);
}

TEST(SceneLoader, ImpactSpeedFromTheSceneWins) {
  const Scene s = load(edited(kUnnamedHopper, "end_time = 0.5", "end_time = 0.5\nexpected_impact_speed = 0.7"));
  const TimeStepReport rep = compute_time_step(s);
  EXPECT_DOUBLE_EQ(rep.impact_speed, 0.7);
  EXPECT_EQ(rep.impact_speed_source, "scene");
}

}  // namespace
}  // namespace sg

namespace sg {
namespace {

// The largest |x| of 4000 steps of kick (v += h/2 a), drift, a = −ω² x − 2ζω v (the half-kicked v, as
// the contact law reads it), kick, from x = 1 at rest.
double verlet_amplitude(double omega, double zeta, double h) {
  double x = 1, v = 0, a = -omega * omega * x, largest = 0;
  for (int k = 0; k < 4000; ++k) {
    v += 0.5 * h * a;
    x += h * v;
    a = -omega * omega * x - 2 * zeta * omega * v;
    v += 0.5 * h * a;
    largest = std::max(largest, std::abs(x));
  }
  return largest;
}

TEST(SceneLoader, TheDampedStepLimitIsWhereTheVerletStepTurnsUnstable) {
  for (const double zeta : {0.0, 0.2, 1.0, 14.3}) {
    const double limit = damped_step_limit(zeta);  // ω h
    EXPECT_LT(verlet_amplitude(1.0, zeta, 0.99 * limit), 2.0) << "ζ = " << zeta;
    EXPECT_GT(verlet_amplitude(1.0, zeta, 1.01 * limit), 1e3) << "ζ = " << zeta;
  }
  EXPECT_DOUBLE_EQ(damped_step_limit(0.0), 2.0);
}

TEST(SceneLoader, ATimeStepAboveTheDampedLimitIsRefused) {
  // Nearly plastic grains (e = 10⁻³): ζ = √(5/6)|β| ≈ 14, and 0.1 T_R, safe for e = 0.5, is not.
  std::string plastic = edited(kNamedHopper, "restitution = 0.5", "restitution = 0.001");
  plastic = edited(plastic, "restitution = 0.6", "restitution = 0.001");
  EXPECT_TRUE(rejected(plastic, line_of(plastic, "dt_fraction"), "time.dt_fraction",
                       {"is above the stability limit", "damping ratio 14.3",
                        "lower dt below it (dt_fraction ≤ 0.07"}));
  const TimeStepReport elastic = compute_time_step(load(kNamedHopper));
  EXPECT_GT(elastic.stable_dt, 0.5 * elastic.rayleigh_time) << "e = 0.5 is bound by the Rayleigh criterion";
  EXPECT_TRUE(loads(edited(plastic, "dt_fraction = 0.1", "dt_fraction = 0.07")).empty());
}

}  // namespace
}  // namespace sg
