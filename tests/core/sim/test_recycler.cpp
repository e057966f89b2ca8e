// Re-insertion of discharged grains (core/sim/recycler.h): new grains go into the band at the top of
// the hopper, above the pile but never above grains that are still falling from earlier re-insertions.
#include <gtest/gtest.h>

#include <random>

#include "core/sim/recycler.h"

namespace sg {
namespace {

constexpr double kD = 0.004;  // grain diameter, m

HopperSpec test_hopper() {
  HopperSpec h;
  h.width = 40 * kD;
  h.thickness = 3 * kD;
  h.height = 0.30;
  h.sizes.kind = SizeDistribution::Kind::Monodisperse;
  h.sizes.diameter = kD;
  return h;
}

// One grain at (x, z) in the middle of the thickness, with `contacts` contacts.
void add_grain(ParticleState& s, double x, double z, int contacts) {
  const std::size_t i = s.size();
  s.resize(i + 1);
  s.x[i] = x, s.y[i] = 1.5 * kD, s.z[i] = z;
  s.radius[i] = 0.5 * kD;
  s.mass[i] = 1e-4;
  s.id[i] = static_cast<int>(i);
  s.contacts[i] = contacts;
}

// What a backend's top_layer(recycling_obstacle_level(h)) returns for this state, and the movers' radii.
std::vector<Vec3d> place(const ParticleState& s, std::size_t mover, const HopperSpec& h, std::mt19937_64& rng) {
  TopLayer top;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.z[i] + s.radius[i] >= recycling_obstacle_level(h))
      top.index.push_back(i), top.centre.push_back({s.x[i], s.y[i], s.z[i]}), top.radius.push_back(s.radius[i]);
  return place_at_top(top, {mover}, {s.radius[mover]}, h, rng);
}

TEST(Recycler, FallingGrainsDoNotLiftTheInsertionBand) {
  const HopperSpec h = test_hopper();
  ParticleState s;
  // A bed 20 d deep whose grains touch each other, and a column of grains re-inserted earlier that
  // are still falling (no contacts), reaching far above the walls.
  for (int k = 0; k < 20; ++k)
    for (int i = 0; i < 39; ++i) add_grain(s, -19 * kD + i * kD, (k + 0.5) * kD, 4);
  for (int k = 0; k < 10; ++k) add_grain(s, 0.0, h.height + k * 0.1, 0);
  const std::size_t mover = 0;  // a bed grain that was discharged
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const auto spots = place(s, mover, h, rng);
    ASSERT_EQ(spots.size(), 1u);
    EXPECT_GE(spots[0].z, h.height - 3 * kD) << "trial " << trial;
    EXPECT_LE(spots[0].z, h.height) << "trial " << trial << ": inserted above the walls";
  }
}

TEST(Recycler, APileThatFillsTheBandPushesNewGrainsAboveIt) {
  const HopperSpec h = test_hopper();
  ParticleState s;
  // A simple cubic pile of touching grains (spacing d: no hole a grain fits in) from 5 d below the top
  // of the walls to 2 d above it, three rows through the thickness.
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 40; ++i) {
        add_grain(s, -19.5 * kD + i * kD, h.height - 5 * kD + k * kD, 4);
        s.y.back() = (j + 0.5) * kD;
      }
  add_grain(s, 0.0, 0.5 * kD, 3);  // the grain that left
  std::mt19937_64 rng(11);
  const auto spots = place(s, s.size() - 1, h, rng);
  EXPECT_GE(spots[0].z, h.height + 3 * kD - 1e-12);  // a diameter above the top layer's centres
}

}  // namespace
}  // namespace sg
