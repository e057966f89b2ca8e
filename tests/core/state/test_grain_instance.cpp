// pack_grain_instances: the render record of a grain, and its free-fall deviation |a − g| / |g|.
#include <gtest/gtest.h>

#include <cmath>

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

TEST(GrainInstance, DeviceViewIsRefused) {
  ParticleView v;
  v.space = MemorySpace::Device;
  GrainInstance out[1];
  EXPECT_THROW(pack_grain_instances(v, {0, 0, -9.81}, out), std::runtime_error);
}

}  // namespace
}  // namespace sg
