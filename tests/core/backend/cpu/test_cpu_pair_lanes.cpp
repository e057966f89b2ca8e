// The CPU pair loop's lanes (core/backend/cpu/cpu_pair_lanes.h, core/physics/lanes.h): every lane
// gives the scalar law's bits, for the width this build has (compiled, like the backend, with
// SANDGLASS_NATIVE's options).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/backend/cpu/cpu_pair_lanes.h"
#include "core/scene/scene.h"

namespace sg {
namespace {

bool same_bits(const Vec3d& a, const Vec3d& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Grains on a jittered lattice, spaced so that about half of the listed pairs touch, moving and
// spinning at random, with springs of every kind: none yet, sticking, and large enough to slide.
struct Cluster {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, radius, mass;
  std::vector<std::int32_t> material;
  GrainArrays<double> g;
  explicit Cluster(int n, bool planar, std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &radius, &mass}) v->resize(n);
    material.resize(n);
    for (int i = 0; i < n; ++i) {
      x[i] = 0.0039 * (i % 4) + 2e-4 * u(rng), y[i] = planar ? 0.0 : 0.0039 * ((i / 4) % 4) + 2e-4 * u(rng);
      z[i] = 0.0039 * (i / 16) + 2e-4 * u(rng);
      vx[i] = 0.1 * u(rng), vy[i] = planar ? 0.0 : 0.1 * u(rng), vz[i] = 0.1 * u(rng);
      wx[i] = planar ? 0.0 : 20 * u(rng), wy[i] = 20 * u(rng), wz[i] = planar ? 0.0 : 20 * u(rng);
      radius[i] = 0.002 * (1 + 0.05 * u(rng)), mass[i] = 2500 * 4.18879 * std::pow(radius[i], 3);
      material[i] = i % 2;
    }
    g.n = n, g.x = x.data(), g.y = y.data(), g.z = z.data(), g.vx = vx.data(), g.vy = vy.data(), g.vz = vz.data();
    g.wx = wx.data(), g.wy = wy.data(), g.wz = wz.data(), g.radius = radius.data(), g.mass = mass.data();
    g.material = material.data();
  }
};

// Two materials, so that the pairs' properties differ from lane to lane.
std::vector<PairMaterial<double>> two_materials() {
  std::vector<PairMaterial<double>> p(4);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      p[a * 2 + b] = with_damping(PairMaterial<double>{2.7e7 * (1 + a + b), 1.0e7 * (1 + a + b), -0.2,
                                                       0.3 + 0.1 * (a + b)});
  return p;
}

// Two evaluations of the same list, the grains moved apart between them so that some contacts open:
// the second finds the springs of those that touched at the first by the rows' flags
// (GrainRows::touched), and drops them.
template <bool kFriction, bool kSpin, bool kPlanar>
void expect_lanes_equal_the_scalar_law(bool clamp_normal, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Cluster c(48, kPlanar, rng);
  const std::vector<PairMaterial<double>> pairs = two_materials();
  GrainForceModel<double> model;
  model.dt = 4e-6, model.clamp_normal = clamp_normal, model.n_materials = 2, model.grain_pairs = pairs.data();
  // Every grain lists every later grain (a row of a half list), with a spring of each kind; row q is
  // grain q.
  NeighborList list;
  list.offset.push_back(0);
  for (int i = 0; i < c.g.n; ++i) {
    for (int j = i + 1; j < c.g.n; ++j) {
      list.partner.push_back(j);
      const int kind = static_cast<int>(rng() % 3);
      const double size = kind == 0 ? 0.0 : (kind == 1 ? 1e-7 : 1e-4);  // none, sticking, sliding (m)
      list.spring.push_back(Vec3d{u(rng), u(rng), u(rng)} * size);
    }
    list.offset.push_back(static_cast<std::int64_t>(list.partner.size()));
    list.row_of.push_back(i);
  }
  std::vector<Vec3d> spring_scalar = list.spring;
  GrainRows rows;
  rows.index(list, 1);
  PairBatch batch;
  int touching = 0, sliding = 0, opened = 0;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1)
      for (int i = 0; i < c.g.n; ++i) c.x[i] *= 1.03, c.z[i] *= 1.03;  // 0.12 mm further apart per 4 mm
    for (int i = 0; i < c.g.n; ++i) rows.put<kSpin, kPlanar>(c.g, i, i, true);
    for (int i = 0; i < c.g.n; ++i) {
      const std::int64_t b = list.offset[i];
      const int count = static_cast<int>(list.offset[i + 1] - b);
      batch.clear();
      gather_touching<kFriction, kSpin, kPlanar>(rows, list, i, batch);
      evaluate_pairs<kFriction, kSpin>(rows, model, batch);
      // The scalar law, pair by pair.
      const GrainAtContact<double> a = grain_at_contact<double, kSpin, kPlanar>(c.g, i, model);
      int k = 0;
      for (int e = 0; e < count; ++e) {
        Vec3d f, t_i{0, 0, 0}, t_j{0, 0, 0};
        const Vec3d before = spring_scalar[b + e];
        const int j = list.partner[b + e];
        if (!listed_contact<double, kFriction, kSpin, kPlanar>(c.g, a, j, &spring_scalar[b + e], model, f, t_i, t_j)) {
          EXPECT_TRUE(same_bits(list.spring[b + e], spring_scalar[b + e])) << "an opened contact's spring";
          opened += pass == 1 && glm::dot(before, before) > 0;
          continue;
        }
        touching += pass == 0;
        sliding += pass == 0 && kFriction && glm::dot(before, before) > 1e-9;
        ASSERT_LT(k, batch.n);
        EXPECT_EQ(batch.partner[k], j);
        const double* out = batch.at(k);
        const auto column3 = [&](int c) {
          return Vec3d{out[c * PairBatch::kStride], out[(c + 1) * PairBatch::kStride],
                       out[(c + 2) * PairBatch::kStride]};
        };
        const Vec3d lf = column3(PairBatch::kFx), lti = column3(PairBatch::kTix), ltj = column3(PairBatch::kTjx);
        EXPECT_TRUE(same_bits(lf, f)) << "pass " << pass << ", pair " << i << "–" << j;
        EXPECT_TRUE(same_bits(lti, t_i) && same_bits(ltj, t_j)) << "pass " << pass << ", pair " << i << "–" << j;
        EXPECT_TRUE(same_bits(list.spring[b + e], spring_scalar[b + e]))
            << "pass " << pass << ", pair " << i << "–" << j;
        ++k;
      }
      EXPECT_EQ(k, batch.n);
    }
  }
  // The cluster exercises what it should: many touching pairs, some of them sliding, contacts that
  // opened between the passes, and rows whose touching pairs are not a multiple of the lanes.
  EXPECT_GT(touching, 50);
  if (kFriction) {
    EXPECT_GT(sliding, 10);
    EXPECT_GT(opened, 5);
  }
}

TEST(CpuPairLanes, EveryLaneGivesTheScalarLawsBits) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    expect_lanes_equal_the_scalar_law<true, true, false>(true, seed);
    expect_lanes_equal_the_scalar_law<true, true, false>(false, seed);
  }
}

TEST(CpuPairLanes, EveryVariantGivesTheScalarLawsBits) {
  expect_lanes_equal_the_scalar_law<true, false, false>(true, 4);
  expect_lanes_equal_the_scalar_law<false, false, false>(true, 5);
  expect_lanes_equal_the_scalar_law<true, true, true>(true, 6);
  expect_lanes_equal_the_scalar_law<false, false, true>(false, 7);
}

TEST(CpuPairLanes, SquareRootAndAbsoluteValueAreTheScalarOnesLaneByLane) {
  const double values[] = {7.0, -3.5, 0.0, -0.0, 1e-300, 2.0, 1e300, 0.25};
  PairLanes x;
  for (int l = 0; l < kPairLanes; ++l) x[l] = values[l % 8] < 0 ? values[l % 8] : values[l % 8] * (1 + l);
  const PairLanes r = sqrt(fabs(x)), s = select(x > PairLanes(1.0), x, PairLanes(-1.0));
  for (int l = 0; l < kPairLanes; ++l) {
    const double want = std::sqrt(std::fabs(x[l]));
    EXPECT_EQ(std::memcmp(&want, &r.v[l], sizeof want), 0) << "lane " << l;
    EXPECT_EQ(s[l], x[l] > 1.0 ? x[l] : -1.0);
  }
  EXPECT_FALSE(any(x > PairLanes(1e301)));
  EXPECT_TRUE(any(x > PairLanes(6.0)));
}

}  // namespace
}  // namespace sg
