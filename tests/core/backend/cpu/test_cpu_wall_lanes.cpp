// The CPU force loop's walls in lanes (core/backend/cpu/cpu_wall_lanes.h): every grain's sums and
// springs are the bits of the scalar wall_contacts(), for each kind of wall and each variant, at the
// width this build has (compiled, like the backend, with SANDGLASS_NATIVE's options).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/backend/cpu/cpu_wall_lanes.h"
#include "core/scene/scene.h"

namespace sg {
namespace {

template <class T>
bool same_wall_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A box of walls of every kind: the two plates of a quasi-2D hopper (planes), its flat bottom with the
// outlet open (a rectangle with a slot), a disc with its hole and the inside of a cylinder.
std::vector<Wall<double>> walls() {
  std::vector<Wall<double>> w(5);
  w[0].kind = WallKind::Plane, w[0].origin = {0, 0, 0}, w[0].normal = {0, 1, 0};
  w[1].kind = WallKind::Plane, w[1].origin = {0, 0.012, 0}, w[1].normal = {0, -1, 0};
  w[2].kind = WallKind::Rectangle, w[2].origin = {0.02, 0.006, 0}, w[2].normal = {0, 0, 1};
  w[2].axis_u = {1, 0, 0}, w[2].axis_v = {0, 1, 0}, w[2].half_u = 0.02, w[2].half_v = 0.006;
  w[2].slot_half_width = 0.006, w[2].slot_open = true;
  w[3].kind = WallKind::Disc, w[3].origin = {0.02, 0.006, 0.03}, w[3].normal = {0, 0, 1}, w[3].half_u = 0.01;
  w[3].slot_half_width = 0.003, w[3].slot_open = true;
  w[4].kind = WallKind::Cylinder, w[4].origin = {0.02, 0.006, 0}, w[4].normal = {0, 0, 1}, w[4].half_u = 0.02;
  return w;
}

template <bool kFriction, bool kSpin>
void expect_lanes_equal_the_scalar_walls(bool clamp_normal, bool use_near, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  const std::vector<Wall<double>> wall = walls();
  const int nw = static_cast<int>(wall.size());
  // Two grain materials, each with its own pair with every wall.
  std::vector<PairMaterial<double>> pairs(2 * nw);
  for (int m = 0; m < 2; ++m)
    for (int w = 0; w < nw; ++w)
      pairs[m * nw + w] = with_damping(PairMaterial<double>{2.7e7 * (1 + m + 0.1 * w), 1.0e7 * (1 + m), -0.2 - 0.01 * w,
                                                            0.3 + 0.05 * (m + w)});
  GrainForceModel<double> model;
  model.gravity = {0, 0, -9.81}, model.dt = 4e-6, model.clamp_normal = clamp_normal;
  model.n_walls = nw, model.walls = wall.data(), model.wall_pairs = pairs.data();
  const int n = 400;
  std::vector<GrainAtContact<double>> grain(n);
  std::vector<std::uint32_t> near(n);
  for (int i = 0; i < n; ++i) {
    GrainAtContact<double>& a = grain[i];
    a.r = 0.002 * (1 + 0.05 * u(rng)), a.m = 2500 * 4.18879 * std::pow(a.r, 3), a.material = i % 2;
    // Near the plates, the bottom and its slot's edges, the disc and the cylinder by turns.
    a.x = {0.02 + 0.019 * u(rng), 0.006 + 0.0065 * u(rng), 0.0045 * u01(rng)};
    if (i % 3 == 1) a.x.z = 0.03 + 0.003 * u(rng);
    a.x_wall = a.x;
    a.v = Vec3d{u(rng), u(rng), u(rng)} * 0.1, a.w = kSpin ? Vec3d{u(rng), u(rng), u(rng)} * 20.0 : Vec3d{0, 0, 0};
    near[i] = use_near ? walls_within(model, a.x, a.r, 0.0004) : ~0u;
  }
  // Springs of every kind: none yet, sticking and large enough to slide (m).
  std::vector<Vec3d> springs_lanes(static_cast<std::size_t>(n) * nw);
  for (Vec3d& s : springs_lanes) {
    const int kind = static_cast<int>(rng() % 3);
    s = Vec3d{u(rng), u(rng), u(rng)} * (kind == 0 ? 0.0 : (kind == 1 ? 1e-7 : 1e-4));
  }
  std::vector<Vec3d> springs_scalar = springs_lanes;
  std::vector<ContactSums> sums(n);
  WallBatch batch;
  int touching = 0;
  for (int i = 0; i < n; ++i) {
    sums[i].force = grain[i].m * model.gravity;
    gather_walls<kFriction, kSpin>(grain[i], {springs_lanes.data() + static_cast<std::size_t>(i) * nw, 1}, model,
                                   near[i], &sums[i], batch);
    if (batch.n >= 13) evaluate_and_sum_walls<kFriction, kSpin>(model.dt, clamp_normal, batch), batch.clear();
  }
  evaluate_and_sum_walls<kFriction, kSpin>(model.dt, clamp_normal, batch);
  for (int i = 0; i < n; ++i) {
    Vec3d force = grain[i].m * model.gravity, torque{0, 0, 0};
    const int contacts =
        wall_contacts<double, kFriction, kSpin>(grain[i], {springs_scalar.data() + static_cast<std::size_t>(i) * nw, 1},
                                                model, force, torque, near[i]);
    touching += contacts;
    EXPECT_EQ(sums[i].contacts, contacts) << "grain " << i;
    EXPECT_TRUE(same_wall_bits(sums[i].force, force)) << "grain " << i;
    EXPECT_TRUE(same_wall_bits(sums[i].torque, torque)) << "grain " << i;
    for (int w = 0; w < nw; ++w)
      EXPECT_TRUE(same_wall_bits(springs_lanes[i * nw + w], springs_scalar[i * nw + w]))
          << "grain " << i << ", wall " << w;
  }
  // Enough touching contacts for many full and partial batches of lanes.
  EXPECT_GT(touching, 100);
}

TEST(CpuWallLanes, EveryGrainsWallSumsAreTheScalarLoopsBits) {
  for (std::uint32_t seed : {1u, 2u}) {
    expect_lanes_equal_the_scalar_walls<true, true>(true, true, seed);
    expect_lanes_equal_the_scalar_walls<true, true>(false, false, seed);
  }
}

TEST(CpuWallLanes, EveryVariantGivesTheScalarLoopsBits) {
  expect_lanes_equal_the_scalar_walls<true, false>(true, true, 3);
  expect_lanes_equal_the_scalar_walls<false, false>(true, true, 4);
  expect_lanes_equal_the_scalar_walls<false, false>(false, false, 5);
}

}  // namespace
}  // namespace sg
