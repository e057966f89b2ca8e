// The CUDA backend's on-device sampling (totals, top layer, grains below, field sums, render records)
// against the host-view implementations of the Backend base class applied to the same GPU state.
// Skips, with the reason, where no usable GPU is present (CI).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>
#ifdef SANDGLASS_WITH_CUDA
#include <cuda_runtime.h>
#endif

#include "core/backend/backend.h"
#include "core/scene/scene_loader.h"
#include "core/sim/simulation.h"
#include "core/stats/fields.h"
#include "support/gpu_skip.h"
#include "support/paths.h"
#include "support/state_compare.h"
#include "support/switch_runs.h"

namespace sg {
namespace {

std::unique_ptr<Backend> settled_gpu_backend(const std::string& precision = "double") {
  const Scene s = load_scene_file(test::source_dir() + "/tests/data/scenes/settling_2000.toml").scene;
  BackendOptions opt;
  opt.precision = precision;
  auto b = make_backend("cuda", s, opt);
  b->advance(1500);
  return b;
}

// In both precisions: the device converts each stored value to double and sums in double in a fixed
// order; the host sums the same doubles in index order.
TEST(CudaSampling, TotalsMatchTheHostView) {
  SKIP_WITHOUT_GPU();
  for (const char* precision : {"double", "float"}) {
    SCOPED_TRACE(precision);
    const double rel = 1e-12;
    auto b = settled_gpu_backend(precision);
    const StateTotals d = b->totals(0.05), h = b->Backend::totals(0.05);
    EXPECT_NEAR(d.kinetic_translational, h.kinetic_translational, rel * h.kinetic_translational);
    EXPECT_NEAR(d.kinetic_rotational, h.kinetic_rotational, rel * h.kinetic_rotational);
    EXPECT_EQ(d.contacts, h.contacts);
    EXPECT_EQ(d.above, h.above);
    EXPECT_GT(h.above, 0);
    const StateTotals again = b->totals(0.05);
    EXPECT_EQ(again.kinetic_translational, d.kinetic_translational) << "the device reduction is not deterministic";
  }
}

TEST(CudaSampling, TopLayerAndGrainsBelowMatchTheHostView) {
  SKIP_WITHOUT_GPU();
  auto b = settled_gpu_backend();
  const double level = 0.06;
  const TopLayer d = b->top_layer(level), h = b->Backend::top_layer(level);
  ASSERT_EQ(d.index, h.index);
  ASSERT_GT(d.index.size(), 3u);
  for (std::size_t k = 0; k < d.index.size(); ++k) {
    EXPECT_EQ(d.centre[k].z, h.centre[k].z);
    EXPECT_EQ(d.radius[k], h.radius[k]);
  }
  const GrainSelection dev = b->grains_below(0.01), host = b->Backend::grains_below(0.01);
  EXPECT_EQ(dev.index, host.index);
  EXPECT_EQ(dev.mass, host.mass);
  EXPECT_EQ(dev.radius, host.radius);
  EXPECT_EQ(dev.centre, host.centre);
  EXPECT_EQ(dev.velocity, host.velocity);
  EXPECT_EQ(dev.spin, host.spin);
  EXPECT_FALSE(dev.index.empty());
}

TEST(CudaSampling, FieldSumsMatchTheHostAccumulator) {
  SKIP_WITHOUT_GPU();
  auto b = settled_gpu_backend();
  FieldGrid grid;
  grid.u0 = -0.06, grid.z0 = 0, grid.cell = 0.004, grid.nu = 30, grid.nz = 20, grid.thickness = 0.012;
  const Vec3d g{0, 0, -9.81};
  FieldAccumulator host(grid, g, {0.05, 0.1, 0.5}), device(grid, g, {0.05, 0.1, 0.5});
  for (int k = 0; k < 3; ++k) {
    host.add(b->host_view());
    ASSERT_TRUE(b->sample_fields(grid.params(), g, host.epsilons()));
    b->advance(50);
  }
  std::vector<double> sums;
  double snapshots = 0;
  ASSERT_TRUE(b->take_field_sums(sums, snapshots));
  EXPECT_EQ(snapshots, 3.0);
  device.add_sums(sums, snapshots);
  double grains = 0;
  for (int k = 0; k < grid.nz; ++k)
    for (int i = 0; i < grid.nu; ++i) {
      const CellAverages a = host.cell(i, k), c = device.cell(i, k);
      grains += a.samples;
      ASSERT_EQ(a.samples, c.samples);
      EXPECT_NEAR(a.vz, c.vz, 1e-12);
      EXPECT_NEAR(a.packing_fraction, c.packing_fraction, 1e-12);
      EXPECT_NEAR(a.contacts, c.contacts, 1e-12);
      for (std::size_t e = 0; e < a.free_fall.size(); ++e) EXPECT_NEAR(a.free_fall[e], c.free_fall[e], 1e-12);
    }
  EXPECT_GT(grains, 1000);
  EXPECT_FALSE(b->take_field_sums(sums, snapshots)) << "the sums were not cleared";
}

#ifdef SANDGLASS_WITH_CUDA
// Each cell adds its grains in grain order (a sort by cell, then one thread per cell), not in the order
// atomics would arrive: two backends in the same state give the same bits of every sum, so that a
// resumed GPU run writes the fields of the uninterrupted one.
TEST(CudaSampling, FieldSumsAreTheSameBitsEveryTime) {
  SKIP_WITHOUT_GPU();
  FieldGrid grid;
  grid.u0 = -0.06, grid.z0 = 0, grid.cell = 0.004, grid.nu = 30, grid.nz = 20, grid.thickness = 0.012;
  const Vec3d g{0, 0, -9.81};
  const std::vector<double> eps{0.05, 0.1, 0.5};
  std::vector<double> sums[2];
  for (std::vector<double>& out : sums) {
    auto b = settled_gpu_backend("float");
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(b->sample_fields(grid.params(), g, eps)), b->advance(50);
    double snapshots = 0;
    ASSERT_TRUE(b->take_field_sums(out, snapshots));
  }
  ASSERT_EQ(sums[0].size(), sums[1].size());
  EXPECT_EQ(std::memcmp(sums[0].data(), sums[1].data(), sums[0].size() * sizeof(double)), 0);
}

TEST(CudaSampling, RenderRecordsOnTheDeviceMatchTheHostPack) {
  SKIP_WITHOUT_GPU();
  auto b = settled_gpu_backend();
  const std::size_t n = b->grain_count();
  std::vector<GrainInstance> host(n), from_device(n);
  b->Backend::pack_instances(host.data(), MemorySpace::Host, {0, 0, -9.81});
  GrainInstance* dev = nullptr;
  ASSERT_EQ(cudaMalloc(&dev, n * sizeof(GrainInstance)), cudaSuccess);
  b->pack_instances(dev, MemorySpace::Device, {0, 0, -9.81});
  ASSERT_EQ(cudaMemcpy(from_device.data(), dev, n * sizeof(GrainInstance), cudaMemcpyDeviceToHost), cudaSuccess);
  cudaFree(dev);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(host[i].x, from_device[i].x);
    ASSERT_EQ(host[i].vz, from_device[i].vz);
    ASSERT_NEAR(host[i].free_fall_deviation, from_device[i].free_fall_deviation, 1e-6);
  }
}

#endif

// A recycling hopper run on the GPU samples its fields on the device: they must be there after finish().
TEST(CudaSampling, HopperRunGetsItsFieldsFromTheDevice) {
  SKIP_WITHOUT_GPU();
  Scene s = load_scene_file(test::source_dir() + "/tests/data/scenes/small_hopper.toml").scene;
  Simulation sim(s, "cuda", BackendOptions{});
  sim.run(s.end_time, nullptr);
  ASSERT_NE(sim.fields(), nullptr);
  EXPECT_GT(sim.fields()->snapshots(), 0u);
  EXPECT_GT(sim.timeseries().back().discharged_grains, 0);
}

// The device-side statistics and checks only look, and where advance() calls end (which they set) does
// not change the bits (the two half kicks at a cut are two additions, as inside a call).
TEST(CudaSampling, StatisticsAndChecksLeaveTheTrajectoryAlone) {
  SKIP_WITHOUT_GPU();
  const Scene s = load_scene_file(test::source_dir() + "/tests/data/scenes/small_hopper.toml").scene;
  for (const char* precision : {"float", "double"})
    EXPECT_TRUE(test::switches_leave_the_trajectory_alone(s, "cuda", precision)) << precision;
}

// Simulation::run cuts a run into slices by wall-clock time (for the progress reports), so how often
// advance() ends changes from one run to the next; the trajectory must not: a run reporting every
// 0.1 ms of wall time (many short slices) ends in the bits of one that never reports.
TEST(CudaSampling, TwoRunsOfAHopperGiveTheSameBitsHoweverTheyAreSliced) {
  SKIP_WITHOUT_GPU();
  Scene s = load_scene_file(test::source_dir() + "/tests/data/scenes/small_hopper.toml").scene;
  s.end_time = 0.3;
  for (const char* precision : {"float", "double"}) {
    BackendOptions opt;
    opt.precision = precision;
    Simulation quiet(s, "cuda", opt), chatty(s, "cuda", opt);
    quiet.run(s.end_time, nullptr);
    int reports = 0;
    chatty.run(
        s.end_time, [&reports](const Progress&) { ++reports; }, 1e-4);
    EXPECT_GT(reports, 10) << precision;
    EXPECT_EQ(quiet.steps(), chatty.steps());
    EXPECT_TRUE(test::same_values(quiet.backend().host_view(), chatty.backend().host_view())) << precision;
  }
}

}  // namespace
}  // namespace sg
