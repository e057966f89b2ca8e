// The CUDA backend's on-device stability check (core/backend/cuda/cuda_health.cu) and its device-side
// checkpoint, against the Backend base class's host scan of the same GPU state, and a blow-up on the GPU
// stopping the run with a healthy last good state. Skips, with the reason, where no usable GPU is present.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/backend/backend.h"
#include "core/scene/scene_loader.h"
#include "core/sim/health_monitor.h"
#include "support/blow_up.h"
#include "support/gpu_skip.h"
#include "support/paths.h"

namespace sg {
namespace {

Scene settling_scene() {
  return load_scene_file(test::source_dir() + "/tests/data/scenes/settling_2000.toml").scene;
}

std::unique_ptr<Backend> settled_gpu(const Scene& s, const std::string& precision = "double") {
  BackendOptions opt;
  opt.precision = precision;
  auto b = make_backend("cuda", s, opt);
  b->advance(1500);  // the rained-in grains have landed: resting contacts with walls and each other
  return b;
}

// rel: the relative tolerance of the sums and values. The device converts each stored value to double
// before any arithmetic, in either precision, as the host does: only the order of the sums (and nvcc's
// multiply-add contraction) differ. same_fastest: also the fastest grain's id; the device orders grains
// by v² rounded to float, so near-ties (within 6e-8 relative) go to the lowest index there.
void expect_same_report(const HealthReport& device, const HealthReport& host, double rel, bool same_fastest = true) {
  EXPECT_EQ(device.issue, host.issue);
  EXPECT_EQ(device.grain_id, host.grain_id);
  EXPECT_EQ(device.other_id, host.other_id);
  EXPECT_NEAR(device.value, host.value, rel * std::abs(host.value) + 1e-300);
  EXPECT_NEAR(device.kinetic_energy, host.kinetic_energy, rel * host.kinetic_energy);
  EXPECT_NEAR(device.potential_energy, host.potential_energy, rel * std::abs(host.potential_energy));
  EXPECT_NEAR(device.total_mass, host.total_mass, rel * host.total_mass);
  if (same_fastest) EXPECT_EQ(device.fastest_id, host.fastest_id);
  EXPECT_NEAR(device.fastest_speed, host.fastest_speed, rel * host.fastest_speed);
}

TEST(CudaHealth, DeviceScanMatchesTheHostScanOfTheSameState) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling_scene();
  for (const char* precision : {"double", "float"}) {
    SCOPED_TRACE(precision);
    const double rel = 1e-12;
    auto b = settled_gpu(s, precision);
    HealthLimits lim = health_limits(s);
    const HealthReport healthy = b->check_health(lim);
    EXPECT_TRUE(healthy.ok()) << "a settling packing at the scene's limits";
    expect_same_report(healthy, b->Backend::check_health(lim), rel);
    EXPECT_GT(healthy.kinetic_energy, 0);

    // So small a limit that every resting contact fails it: the device must name the same first grain
    // (lowest index of the state as the host view lists it) and the same partner or wall.
    lim.max_overlap_fraction = 1e-6;
    const HealthReport overlap = b->check_health(lim);
    ASSERT_FALSE(overlap.ok());
    EXPECT_TRUE(overlap.issue == HealthIssue::GrainOverlap || overlap.issue == HealthIssue::WallOverlap);
    expect_same_report(overlap, b->Backend::check_health(lim), rel);

    // A speed limit below the fastest grain's speed: the same first too-fast grain on both.
    lim = health_limits(s);
    lim.max_speed = 0.5 * healthy.fastest_speed;
    const HealthReport fast = b->check_health(lim);
    ASSERT_FALSE(fast.ok());
    expect_same_report(fast, b->Backend::check_health(lim), rel);
  }
}

// Every kernel of ours with block-shared memory (the health scan's and the totals' reductions) and CUB's
// reduce and sort (the neighbour build) after a few steps, in both precisions: short, so that
// compute-sanitizer's racecheck, which slows kernels down a hundredfold, gets through it in seconds
// (tools/gpu_check.sh racecheck runs it by default).
TEST(CudaHealth, ReductionsMatchTheHostAfterAFewSteps) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling_scene();
  for (const char* precision : {"double", "float"}) {
    SCOPED_TRACE(precision);
    const double rel = 1e-12;
    BackendOptions opt;
    opt.precision = precision;
    auto b = make_backend("cuda", s, opt);
    b->advance(30);
    const HealthLimits lim = health_limits(s);
    // The sums, not the fastest grain's id: falling from rest, many grains have nearly the same speed
    // (see expect_same_report).
    const HealthReport dev = b->check_health(lim);
    EXPECT_TRUE(dev.ok());
    expect_same_report(dev, b->Backend::check_health(lim), rel, false);
    const StateTotals d = b->totals(0.05), h = b->Backend::totals(0.05);
    EXPECT_NEAR(d.kinetic_translational, h.kinetic_translational, rel * h.kinetic_translational);
    EXPECT_GT(h.kinetic_translational, 0);
    EXPECT_EQ(d.contacts, h.contacts);
    EXPECT_EQ(d.above, h.above);
  }
}

TEST(CudaHealth, DeviceCheckpointIsTheStateItKept) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling_scene();
  auto b = settled_gpu(s);
  b->keep_checkpoint();
  const ParticleView kept = b->host_view();
  std::vector<double> z(kept.z, kept.z + kept.count), vz(kept.vz, kept.vz + kept.count);
  std::vector<std::int32_t> id(kept.id, kept.id + kept.count);
  b->advance(300);  // moves on (and may rebuild and reorder): the checkpoint must not move with it
  const ParticleView c = b->checkpoint_view();
  ASSERT_EQ(c.count, z.size());
  for (std::size_t i = 0; i < c.count; ++i) {
    ASSERT_EQ(c.id[i], id[i]) << i;
    ASSERT_EQ(c.z[i], z[i]) << i;
    ASSERT_EQ(c.vz[i], vz[i]) << i;
  }
}

TEST(CudaHealth, BlowUpOnTheGpuStopsTheRunWithAHealthyLastGoodState) {
  SKIP_WITHOUT_GPU();
  Scene s = settling_scene();
  s.dt *= 15;  // 3 T_R: no contact is resolved, the landing grains explode
  test::expect_blow_up_keeps_a_healthy_state(s, "cuda", 20, s.grains.size());
}

}  // namespace
}  // namespace sg
