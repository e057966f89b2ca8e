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
