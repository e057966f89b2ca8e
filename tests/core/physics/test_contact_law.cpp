// Unit tests of the Hertz–Mindlin contact law (core/physics/contact_law.h) and the pair properties.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/physics/contact_law.h"
#include "core/physics/material.h"
#include "core/physics/restitution.h"
#include "core/physics/timestep.h"

namespace sg {
namespace {

Material glass() { return Material{"glass", 48e9, 0.2, 2800, 0.5, 0.4, false}; }
Material steel() { return Material{"steel", 208e9, 0.3, 7850, 0.5, 0.4, false}; }
Material rigid() {
  Material m{"rigid", 0, 0, 0, 0.5, 0.4, true};
  return m;
}

PairMaterial<double> pair(const Material& a, const Material& b, double e = 0.5, double mu = 0.4) {
  return make_pair_material<double>(a, b, e, mu, NormalForceModel::NonAttractive);
}

// A contact point with the given overlap, at rest.
ContactPoint<double> resting(double overlap, double radius = 0.01, double mass = 0.01) {
  return ContactPoint<double>{{0, 0, 1}, overlap, {0, 0, 0}, radius, mass, radius};
}

TEST(PairMaterial, EffectiveModuliFollowTheStandardMixingRules) {
  const Material a = glass(), b = steel();
  const auto p = pair(a, b);
  const double e_inv = (1 - 0.2 * 0.2) / 48e9 + (1 - 0.3 * 0.3) / 208e9;
  const double g_inv = 2 * (2 - 0.2) * (1 + 0.2) / 48e9 + 2 * (2 - 0.3) * (1 + 0.3) / 208e9;
  EXPECT_DOUBLE_EQ(p.effective_youngs, 1 / e_inv);
  EXPECT_DOUBLE_EQ(p.effective_shear, 1 / g_inv);
  // A rigid partner contributes nothing: E* = E/(1−ν²) of the grain alone.
  EXPECT_DOUBLE_EQ(pair(a, rigid()).effective_youngs, 48e9 / (1 - 0.04));
  EXPECT_DOUBLE_EQ(pair(a, rigid()).effective_shear, 48e9 / (2 * 1.8 * 1.2));
}

TEST(ContactLaw, StaticNormalForceScalesAsOverlapToThreeHalves) {
  const auto p = pair(glass(), glass());
  Vec3<double> s1{0, 0, 0}, s2{0, 0, 0};
  const double d = 1e-5;
  const auto f1 = hertz_mindlin(resting(d), p, s1, 1e-7, true);
  const auto f2 = hertz_mindlin(resting(4 * d), p, s2, 1e-7, true);
  EXPECT_NEAR(f2.normal_force / f1.normal_force, 8.0, 1e-12);
  // And equals (4/3) E* √R* δ^{3/2}.
  EXPECT_NEAR(f1.normal_force, 4.0 / 3.0 * p.effective_youngs * std::sqrt(0.01) * std::pow(d, 1.5), 1e-9 * f1.normal_force);
  EXPECT_DOUBLE_EQ(f1.force.z, f1.normal_force);
}

TEST(ContactLaw, NormalDampingMatchesGammaN) {
  const auto p = pair(glass(), glass(), 0.3);
  ContactPoint<double> c = resting(2e-5);
  c.relative_velocity = {0, 0, -0.7};  // approaching
  Vec3<double> spring{0, 0, 0};
  const auto f = hertz_mindlin(c, p, spring, 1e-7, false);
  const double sn = 2 * p.effective_youngs * std::sqrt(c.effective_radius * c.overlap);
  const double gamma_n = -2 * std::sqrt(5.0 / 6.0) * p.damping_beta * std::sqrt(sn * c.effective_mass);
  EXPECT_GT(gamma_n, 0);
  EXPECT_NEAR(f.normal_force, 2.0 / 3.0 * sn * c.overlap + gamma_n * 0.7, 1e-9 * f.normal_force);
}

TEST(ContactLaw, NonAttractiveLawNeverPulls) {
  const auto p = pair(glass(), glass(), 0.1);
  ContactPoint<double> c = resting(1e-7);
  c.relative_velocity = {0, 0, 5.0};  // separating fast: damping outweighs the spring
  Vec3<double> s1{0, 0, 0}, s2{0, 0, 0};
  EXPECT_EQ(hertz_mindlin(c, p, s1, 1e-7, true).normal_force, 0.0);
  EXPECT_LT(hertz_mindlin(c, p, s2, 1e-7, false).normal_force, 0.0);
}

TEST(ContactLaw, CoulombCapHoldsAndResetsTheSpring) {
  const auto p = pair(glass(), glass(), 0.5, 0.3);
  ContactPoint<double> c = resting(2e-5);
  c.relative_velocity = {3.0, 0, 0};  // fast slip along x
  Vec3<double> spring{0, 0, 0};
  const double dt = 1e-6;
  ContactForce<double> f{};
  for (int k = 0; k < 50; ++k) f = hertz_mindlin(c, p, spring, dt, true);
  const Vec3<double> ft = f.force - f.normal_force * c.normal;
  EXPECT_NEAR(std::sqrt(glm::dot(ft, ft)), 0.3 * f.normal_force, 1e-9 * f.normal_force);
  EXPECT_LT(ft.x, 0);  // opposes the slip
  const double st = 8 * p.effective_shear * std::sqrt(c.effective_radius * c.overlap);
  EXPECT_NEAR(st * std::sqrt(glm::dot(spring, spring)), 0.3 * f.normal_force, 1e-9 * f.normal_force);
}

TEST(ContactLaw, StickingSpringGrowsWithSlipBelowTheCap) {
  const auto p = pair(glass(), glass(), 1.0, 10.0);  // e = 1: no damping; huge μ: never slides
  ContactPoint<double> c = resting(2e-5);
  c.relative_velocity = {1e-3, 0, 0};
  Vec3<double> spring{0, 0, 0};
  hertz_mindlin(c, p, spring, 1e-6, true);
  const auto f = hertz_mindlin(c, p, spring, 1e-6, true);
  const double st = 8 * p.effective_shear * std::sqrt(c.effective_radius * c.overlap);
  EXPECT_NEAR(spring.x, 2e-9, 1e-21);
  EXPECT_NEAR(f.force.x, -st * 2e-9, 1e-9 * st * 2e-9);
}

TEST(ContactLaw, SpringIsRotatedIntoTheTangentPlaneKeepingItsLength) {
  const auto p = pair(glass(), glass(), 1.0, 10.0);
  ContactPoint<double> c = resting(2e-5);
  const double a = 0.3;  // the contact normal has turned by 0.3 rad about y
  c.normal = {std::sin(a), 0, std::cos(a)};
  Vec3<double> spring{1e-8, 0, 0};  // was tangent to the old normal (0, 0, 1)
  hertz_mindlin(c, p, spring, 1e-6, true);
  EXPECT_NEAR(glm::dot(spring, c.normal), 0.0, 1e-22);
  EXPECT_NEAR(std::sqrt(glm::dot(spring, spring)), 1e-8, 1e-20);
}

TEST(ContactLaw, TorqueIsLeverArmCrossTangentialForce) {
  const auto p = pair(glass(), glass(), 0.5, 0.3);
  ContactPoint<double> c = resting(2e-5);
  c.relative_velocity = {1.0, 0, 0};
  Vec3<double> spring{0, 0, 0};
  const auto f = hertz_mindlin(c, p, spring, 1e-6, true);
  const Vec3<double> ft = f.force - f.normal_force * c.normal;
  const Vec3<double> expect = glm::cross(-c.lever_arm * c.normal, ft);
  EXPECT_DOUBLE_EQ(f.torque.y, expect.y);
  EXPECT_GT(f.torque.y, 0);  // friction at the bottom opposing +x slip spins the grain forward
}

// Newton's third law to the last bit: each side evaluates the pair itself, mirrored.
TEST(ContactLaw, GrainPairForcesAreExactOpposites) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto p = pair(glass(), steel(), 0.4, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    const double ri = 0.01 * (1 + 0.3 * u(rng)), rj = 0.01 * (1 + 0.3 * u(rng));
    const Vec3<double> xi{0, 0, 0};
    const Vec3<double> dir = glm::normalize(Vec3<double>{u(rng), u(rng), u(rng)});
    const Vec3<double> xj = xi + (ri + rj) * (1 - 0.01 * (1 + u(rng))) * dir;
    const Vec3<double> vi{u(rng), u(rng), u(rng)}, vj{u(rng), u(rng), u(rng)};
    const Vec3<double> wi{50 * u(rng), 50 * u(rng), 50 * u(rng)}, wj{50 * u(rng), 50 * u(rng), 50 * u(rng)};
    const double mi = 0.01, mj = 0.02;
    Vec3<double> si{1e-7 * u(rng), 1e-7 * u(rng), 1e-7 * u(rng)}, sj = -si;
    ContactPoint<double> ci, cj;
    ASSERT_TRUE(grain_grain_contact(xi, vi, wi, ri, mi, xj, vj, wj, rj, mj, ci));
    ASSERT_TRUE(grain_grain_contact(xj, vj, wj, rj, mj, xi, vi, wi, ri, mi, cj));
    for (int step = 0; step < 3; ++step) {
      const auto fi = hertz_mindlin(ci, p, si, 1e-6, true);
      const auto fj = hertz_mindlin(cj, p, sj, 1e-6, true);
      EXPECT_EQ(fi.force.x, -fj.force.x);
      EXPECT_EQ(fi.force.y, -fj.force.y);
      EXPECT_EQ(fi.force.z, -fj.force.z);
      EXPECT_EQ(si.x, -sj.x);
      // Torques: both are −r n × F_t with mirrored n and F_t, so they differ by the radius ratio.
      EXPECT_NEAR(fj.torque.x, fi.torque.x * rj / ri, 1e-12 * (std::abs(fi.torque.x) + 1e-30));
    }
  }
}

TEST(ContactLaw, SeparatedGrainsHaveNoContact) {
  ContactPoint<double> c;
  EXPECT_FALSE(grain_grain_contact<double>({0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.01, 1, {0.0201, 0, 0}, {0, 0, 0},
                                           {0, 0, 0}, 0.01, 1, c));
}

TEST(Restitution, MatchedBetaReboundsAtEForBothLaws) {
  for (double e : {0.05, 0.2, 0.5, 0.8, 0.95}) {
    for (auto model : {NormalForceModel::NonAttractive, NormalForceModel::Attractive})
      EXPECT_NEAR(hertz_rebound_ratio(damping_beta_for(e, model), model), e, 1e-4) << e;
    // The non-attractive law needs more damping than the linear-spring formula gives.
    EXPECT_LT(damping_beta_for(e, NormalForceModel::NonAttractive), damping_beta_from_restitution(e));
  }
  EXPECT_NEAR(hertz_rebound_ratio(0.0, NormalForceModel::NonAttractive), 1.0, 1e-6);
}

TEST(TimeStep, RayleighAndHertzTimesMatchTheirFormulas) {
  // Glass, R = 10 mm: T_R = πR√(ρ/G)/(0.1631ν+0.8766), G = E/(2(1+ν)).
  const double g = 48e9 / 2.4;
  EXPECT_NEAR(rayleigh_time(0.01, 2800, 48e9, 0.2), M_PI * 0.01 * std::sqrt(2800 / g) / (0.1631 * 0.2 + 0.8766), 1e-18);
  // Chung & Ooi test 1 (glass): t_c = 40.34 µs, δ_max = 274.11 µm.
  const double m = 2800 * 4.0 / 3.0 * M_PI * 1e-6, e_star = 48e9 / (2 * (1 - 0.04));
  EXPECT_NEAR(hertz_contact_time(m / 2, 0.005, e_star, 20.0), 40.34e-6, 0.01e-6);
  EXPECT_NEAR(hertz_max_overlap(m / 2, 0.005, e_star, 20.0), 274.11e-6, 0.01e-6);
}

}  // namespace
}  // namespace sg
