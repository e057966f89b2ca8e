// pack_grain_instances: the render record of a grain, and the pictures' free fall: the statistics'
// test |a − g| < ε|g| for a grain that moves (grain_instance.h).
#include <gtest/gtest.h>

#include <cmath>

#include "core/state/drawn_free_fall.h"
#include "core/state/grain_instance.h"

namespace sg {
namespace {

TEST(GrainInstance, FreeFallDeviationFollowsTheStatisticsDefinition) {
  ParticleState s;
  s.resize(3);
  const glm::dvec3 g(0, 0, -9.81);
  for (std::size_t i = 0; i < 3; ++i) s.x[i] = 0.1 * i, s.radius[i] = 0.002, s.vz[i] = -0.5, s.mass[i] = 2e-4;
  s.fz[0] = 2e-4 * -9.81;  // gravity only: free fall
  s.fz[1] = 0;             // held at rest: |0 − g| / |g| = 1
  s.mass[2] = 0;           // unknown mass (a snapshot read back)
  GrainInstance out[3];
  pack_grain_instances(make_host_view(s), g, out);
  EXPECT_NEAR(out[0].free_fall_deviation, 0.0f, 1e-6f);
  EXPECT_FLOAT_EQ(out[1].free_fall_deviation, 1.0f);
  EXPECT_TRUE(std::isinf(out[2].free_fall_deviation));
  EXPECT_FLOAT_EQ(out[1].x, 0.1f);
  EXPECT_FLOAT_EQ(out[1].radius, 0.002f);
  EXPECT_FLOAT_EQ(out[1].vz, -0.5f);
}

// A rattler: no contacts, so a = g exactly, but at rest in its cage of neighbours. It is not drawn
// falling; the same grain once it moves at ½ √(|g| d) is.
TEST(GrainInstance, AContactFreeGrainAtRestIsNotDrawnFalling) {
  const double g = 9.81, r = 0.002;
  const double slow = drawn_free_fall_speed(g, r);
  EXPECT_NEAR(slow, 0.5 * std::sqrt(g * 2 * r), 1e-15);  // 0.099 m/s for a 4 mm grain
  ParticleState s;
  s.resize(3);
  for (std::size_t i = 0; i < 3; ++i) s.radius[i] = r, s.mass[i] = 3e-5, s.fz[i] = -g * 3e-5;
  s.vz = {0.0, -0.98 * slow, -1.02 * slow};  // at rest, just slower, just faster
  GrainInstance out[3];
  pack_grain_instances(make_host_view(s), {0, 0, -g}, out);
  EXPECT_EQ(out[0].free_fall_deviation, float(kNotFalling));
  EXPECT_EQ(out[1].free_fall_deviation, float(kNotFalling));
  EXPECT_NEAR(out[2].free_fall_deviation, 0.0f, 1e-6f);
  // A snapshot's flags follow the same rule at ε.
  EXPECT_EQ(drawn_free_fall_flags(make_host_view(s), {0, 0, -g}, 0.1), (std::vector<std::uint8_t>{0, 0, 1}));
  s.fz[2] = 0;  // moving but held: not in free fall
  EXPECT_EQ(drawn_free_fall_flags(make_host_view(s), {0, 0, -g}, 0.1), (std::vector<std::uint8_t>{0, 0, 0}));
}

TEST(GrainInstance, DeviceViewIsRefused) {
  ParticleView v;
  v.space = MemorySpace::Device;
  GrainInstance out[1];
  EXPECT_THROW(pack_grain_instances(v, {0, 0, -9.81}, out), std::runtime_error);
  EXPECT_THROW(drawn_free_fall_flags(v, {0, 0, -9.81}, 0.1), std::runtime_error);
}

}  // namespace
}  // namespace sg
