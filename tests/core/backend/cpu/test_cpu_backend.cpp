// CPU backend: energy and momentum conservation, determinism across thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "core/backend/cpu/cpu_backend.h"
#include "core/physics/timestep.h"
#include "support/impact_harness.h"
#include "support/scene_samples.h"

namespace sg {
namespace {

double kinetic_energy(const ParticleView& v) {
  double e = 0;
  for (std::size_t i = 0; i < v.count; ++i) {
    e += 0.5 * v.mass[i] * (v.vx[i] * v.vx[i] + v.vy[i] * v.vy[i] + v.vz[i] * v.vz[i]);
    e += 0.2 * v.mass[i] * v.radius[i] * v.radius[i] * (v.wx[i] * v.wx[i] + v.wy[i] * v.wy[i] + v.wz[i] * v.wz[i]);
  }
  return e;
}

// Elastic (e = 1, μ = 0) head-on impact at dt = t_c/50: velocity-Verlet returns the kinetic energy.
TEST(CpuBackend, ElasticImpactConservesKineticEnergy) {
  Scene s = test::load_repo_scene("assets/scenes/validation/chung_ooi_1_glass.toml");
  for (auto& m : s.materials) m.friction = 0;
  for (auto& mu : s.pair_friction) mu = 0;
  const double t_c = 40.34e-6;
  s.dt = t_c / 50;
  BackendOptions opt;
  opt.threads = 1;
  CpuBackend before(s, opt);
  const double e0 = kinetic_energy(before.host_view());
  const test::ImpactRecord r = test::run_impact(s);
  ASSERT_TRUE(r.separated);
  const double e1 = kinetic_energy(make_host_view(r.after));
  EXPECT_LT(std::abs(e1 - e0) / e0, 1e-5) << "relative change " << (e1 - e0) / e0;
}

// A random cloud of grains colliding with each other, no gravity, no walls.
Scene cloud(int n, std::uint64_t seed) {
  Scene s;
  s.name = "cloud";
  s.type = Scene::Type::Particles;
  s.gravity = {0, 0, 0};
  s.materials.push_back(Material{"glass", 5e7, 0.3, 2500, 0.6, 0.5, false});
  s.pair_restitution = {0.6};
  s.pair_friction = {0.5};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int side = static_cast<int>(std::ceil(std::cbrt(n)));
  for (int k = 0; k < n; ++k) {
    ExplicitGrain g;
    g.radius = 0.002 * (1 + 0.2 * u(rng));
    g.position = {0.0045 * (k % side), 0.0045 * ((k / side) % side), 0.0045 * (k / (side * side))};
    g.velocity = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
    g.angular_velocity = {20 * u(rng), 20 * u(rng), 20 * u(rng)};
    s.grains.push_back(g);
  }
  s.dt = 0.2 * rayleigh_time(0.0016, 2500, 5e7, 0.3);
  return s;
}

TEST(CpuBackend, CollisionsConserveLinearMomentum) {
  const Scene s = cloud(300, 3);
  BackendOptions opt;
  opt.threads = 2;
  CpuBackend b(s, opt);
  auto momentum = [](const ParticleView& v) {
    Vec3d p{0, 0, 0};
    for (std::size_t i = 0; i < v.count; ++i) p += v.mass[i] * Vec3d{v.vx[i], v.vy[i], v.vz[i]};
    return p;
  };
  const Vec3d p0 = momentum(b.host_view());
  double scale = 0;
  const ParticleView v0 = b.host_view();
  for (std::size_t i = 0; i < v0.count; ++i) scale += v0.mass[i] * 0.5;
  b.advance(3000);
  const Vec3d p1 = momentum(b.host_view());
  EXPECT_GT(b.counters().neighbor_rebuilds, 1u);  // the grains really moved about
  EXPECT_LT(std::abs(p1.x - p0.x) / scale, 1e-12);
  EXPECT_LT(std::abs(p1.y - p0.y) / scale, 1e-12);
  EXPECT_LT(std::abs(p1.z - p0.z) / scale, 1e-12);
}

bool same_state(const ParticleView& a, const ParticleView& b) {
  if (a.count != b.count) return false;
  const std::size_t bytes = a.count * sizeof(double);
  for (auto [pa, pb] : {std::pair{a.x, b.x},
                        {a.y, b.y},
                        {a.z, b.z},
                        {a.vx, b.vx},
                        {a.vy, b.vy},
                        {a.vz, b.vz},
                        {a.wx, b.wx},
                        {a.wy, b.wy},
                        {a.wz, b.wz}})
    if (std::memcmp(pa, pb, bytes) != 0) return false;
  return true;
}

TEST(CpuBackend, BitIdenticalForOneAndTwoThreads) {
  const Scene s = cloud(400, 5);
  BackendOptions one, two;
  one.threads = 1;
  two.threads = 2;
  CpuBackend a(s, one), b(s, two), c(s, two);
  a.advance(2000);
  b.advance(2000);
  c.advance(2000);
  EXPECT_TRUE(same_state(a.host_view(), b.host_view()));
  EXPECT_TRUE(same_state(b.host_view(), c.host_view()));
}

// The frictionless specialisation (no springs, no spins) gives the general loop's answer to the bit.
// (The grains start without spin: spin cannot change a normal force, but the general loop's ω × r terms
// leave rounding-level traces in v_n that the specialised loop does not have.)
TEST(CpuBackend, FrictionlessSpecialisationEqualsGeneralLoop) {
  Scene s = cloud(400, 9);
  for (auto& mu : s.pair_friction) mu = 0;
  for (auto& g : s.grains) g.angular_velocity = {0, 0, 0};
  ASSERT_TRUE(scene_is_frictionless(s));
  BackendOptions special, general;
  special.threads = general.threads = 2;
  general.specialise = false;
  CpuBackend a(s, special), b(s, general);
  a.advance(1500);
  b.advance(1500);
  EXPECT_TRUE(same_state(a.host_view(), b.host_view()));
  EXPECT_GT(a.counters().neighbor_rebuilds, 1u);
}

// physics.rebuild_trigger: the list is rebuilt once a grain moved that fraction of the skin, so a larger
// trigger rebuilds less often (0.5, the default, is the one that can miss no contact).
TEST(CpuBackend, RebuildTriggerSetsHowOftenTheListIsRebuilt) {
  std::uint64_t rebuilds[3] = {};
  const double triggers[3] = {0.25, 0.5, 1.0};
  for (int k = 0; k < 3; ++k) {
    Scene s = cloud(400, 5);
    s.rebuild_trigger = triggers[k];
    BackendOptions opt;
    opt.threads = 2;
    CpuBackend b(s, opt);
    b.advance(2000);
    rebuilds[k] = b.counters().neighbor_rebuilds;
  }
  EXPECT_GT(rebuilds[0], rebuilds[1]);
  EXPECT_GT(rebuilds[1], rebuilds[2]);
  EXPECT_GT(rebuilds[2], 1u);
  std::printf("rebuilds in 2000 steps at trigger 0.25 / 0.5 / 1 skin: %llu / %llu / %llu\n",
              static_cast<unsigned long long>(rebuilds[0]), static_cast<unsigned long long>(rebuilds[1]),
              static_cast<unsigned long long>(rebuilds[2]));
}

// The force loop looks only at the walls each grain could reach at its last rebuild; closing a slot puts
// a plate under grains that could not reach the open slot's edges, so it must look again. A grain let
// go 0.1 skin above the middle of the open outlet, which is then shut, lands on the plate (it would
// fall through it until its next rebuild, half a skin further down).
TEST(CpuBackend, AGrainAboveAClosingSlotLandsOnThePlate) {
  std::string text = test::edited(test::kUnnamedHopper, "count = 60", "count = 1");
  const Scene s = test::load(text);
  BackendOptions one;
  one.threads = 1;
  CpuBackend b(s, one);
  const double r = s.grains[0].radius, skin = s.neighbor_skin * 2 * r;  // one grain size
  b.set_slot_open(s.outlet_wall, true);
  b.relocate_grains({0}, {Vec3d{0.0, 0.006, r + 0.1 * skin}});
  b.advance(1);
  b.set_slot_open(s.outlet_wall, false);
  double lowest = 1;
  for (int k = 0; k < 150; ++k) {  // 1,500 steps, about 12 ms: it lands after 5 ms
    b.advance(10);
    lowest = std::min(lowest, b.host_view().z[0]);
  }
  std::printf("lowest centre %.4g mm above the plate (radius %.3g mm)\n", 1e3 * lowest, 1e3 * r);
  EXPECT_GT(lowest, 0.9 * r);
  EXPECT_LT(b.host_view().z[0], r + 0.1 * skin) << "it fell onto the plate";
}

}  // namespace
}  // namespace sg
