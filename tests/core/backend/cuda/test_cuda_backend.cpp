// CUDA backend against the CPU backend (the same physics source, so the same answers), on a GPU.
// Every test skips, with the reason, where no usable GPU is present (CI).
#include <gtest/gtest.h>

#include <cmath>

#include "core/backend/backend.h"
#include "core/scene/scene_loader.h"
#include "support/gpu_skip.h"
#include "support/paths.h"
#include "support/state_compare.h"

namespace sg {
namespace {

using test::max_position_difference;

Scene settling() {
  return load_scene_file(test::source_dir() + "/tests/data/scenes/settling_2000.toml").scene;
}

std::unique_ptr<Backend> backend(const std::string& kind, const Scene& s, const std::string& precision = "") {
  BackendOptions opt;
  opt.threads = 2;
  opt.precision = precision;
  return make_backend(kind, s, opt);
}

TEST(CudaBackend, DoubleMatchesCpuOn2000GrainSettling) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling();
  auto cpu = backend("cpu", s), gpu = backend("cuda", s, "double");
  EXPECT_EQ(gpu->name(), "cuda-double");
  // Compare every 500 steps: any divergence is the different summation order of the contact sums
  // (the GPU reorders grains by cell), amplified by the packing's chaos; it must stay tiny.
  for (int k = 1; k <= 4; ++k) {
    cpu->advance(500);
    gpu->advance(500);
    const double diff = max_position_difference(cpu->host_view(), gpu->host_view());
    RecordProperty("max_diff_over_d_after_" + std::to_string(500 * k), std::to_string(diff));
    std::printf("after %d steps: max |x_cpu - x_gpu| = %.3g d\n", 500 * k, diff);
    EXPECT_LT(diff, 1e-9) << "after " << 500 * k << " steps";
  }
  EXPECT_GT(gpu->counters().neighbor_rebuilds, 2u);
}

TEST(CudaBackend, FloatStaysCloseToDouble) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling();
  auto f = backend("cuda", s, "float"), d = backend("cuda", s, "double");
  f->advance(1000);
  d->advance(1000);
  const double diff = max_position_difference(f->host_view(), d->host_view());
  std::printf("float vs double after 1000 steps: %.3g d\n", diff);
  EXPECT_LT(diff, 1e-3);
}

// A rebuild trigger of the whole skin (fewer rebuilds, contacts may be missed) on the GPU gives the
// CPU's answer with the same trigger: the trigger is the same parameter on both backends.
TEST(CudaBackend, RebuildTriggerMatchesCpu) {
  SKIP_WITHOUT_GPU();
  Scene s = settling();
  s.rebuild_trigger = 1.0;
  auto cpu = backend("cpu", s), gpu = backend("cuda", s, "double"), half = backend("cuda", settling(), "double");
  cpu->advance(1000);
  gpu->advance(1000);
  half->advance(1000);
  EXPECT_LT(max_position_difference(cpu->host_view(), gpu->host_view()), 1e-9);
  EXPECT_EQ(gpu->counters().neighbor_rebuilds, cpu->counters().neighbor_rebuilds);
  EXPECT_LT(gpu->counters().neighbor_rebuilds, half->counters().neighbor_rebuilds);
}

// A skin of 1.5 d gives ~40 partners per grain: the list must grow past its first capacity (16) and
// still give the CPU's answer.
TEST(CudaBackend, NeighbourOverflowGrowsTheListAndStaysExact) {
  SKIP_WITHOUT_GPU();
  Scene s = settling();
  s.neighbor_skin = 1.5;
  auto cpu = backend("cpu", s), gpu = backend("cuda", s, "double");
  cpu->advance(300);
  gpu->advance(300);
  EXPECT_LT(max_position_difference(cpu->host_view(), gpu->host_view()), 1e-9);
}

TEST(CudaBackend, RecycleAndDeleteCommandsMatchCpu) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling();
  auto cpu = backend("cpu", s), gpu = backend("cuda", s, "double");
  cpu->advance(200);
  gpu->advance(200);
  // Move grain id 7 and delete ids 0..99, through each backend's own index order.
  for (Backend* b : {cpu.get(), gpu.get()}) {
    ParticleView v = b->host_view();
    std::size_t grain150 = 0;
    for (std::size_t i = 0; i < v.count; ++i)
      if (v.id[i] == 150) grain150 = i;
    b->relocate_grains({grain150}, {Vec3d{0.0, 0.006, 0.25}});
    b->advance(10);
    v = b->host_view();  // indices may have changed (the GPU reorders at rebuilds)
    std::vector<char> keep(v.count, 1);
    for (std::size_t i = 0; i < v.count; ++i)
      if (v.id[i] < 100) keep[i] = 0;
    b->remove_grains(keep);
    b->advance(200);
  }
  ASSERT_EQ(gpu->host_view().count, 1900u);
  EXPECT_LT(max_position_difference(cpu->host_view(), gpu->host_view()), 1e-9);
}

// The frictionless kernel (no springs, no spins) against the CPU's general loop, in double.
TEST(CudaBackend, FrictionlessKernelMatchesCpu) {
  SKIP_WITHOUT_GPU();
  Scene s = settling();
  for (auto& mu : s.pair_friction) mu = 0;
  ASSERT_TRUE(scene_is_frictionless(s));
  BackendOptions general;
  general.threads = 2;
  general.specialise = false;
  auto cpu = make_backend("cpu", s, general), gpu = backend("cuda", s, "double");
  cpu->advance(1000);
  gpu->advance(1000);
  const double diff = max_position_difference(cpu->host_view(), gpu->host_view());
  std::printf("frictionless kernel vs CPU after 1000 steps: %.3g d\n", diff);
  EXPECT_LT(diff, 1e-9);
}

// Float positions lose resolution away from the origin: the same settling run, shifted by X along x,
// in float against double. Prints the table docs/benchmarks.md quotes; asserts only the near-origin
// bound: the chaos of the packing amplifies the rounding of positions (ulp(|x|)), so the divergence
// from double grows with |x| (measured: docs/benchmarks.md).
TEST(CudaBackend, FloatPositionErrorAgainstDistanceFromOrigin) {
  SKIP_WITHOUT_GPU();
  std::printf("offset_m  float_vs_double_after_1000_steps_over_d  float_ulp_over_d\n");
  for (double offset : {0.0, 0.5, 2.0, 8.0, 32.0}) {
    Scene s = settling();
    for (auto& g : s.grains) g.position.x += offset;
    for (auto& w : s.walls) w.origin.x += offset;
    auto f = backend("cuda", s, "float"), d = backend("cuda", s, "double");
    f->advance(1000);
    d->advance(1000);
    const double diff = max_position_difference(f->host_view(), d->host_view());
    const double d_grain = 2 * s.grains[0].radius;
    const double ulp = std::nextafter(float(offset + 0.06), 1e9f) - float(offset + 0.06);
    std::printf("%8.2f  %.3g  %.3g\n", offset, diff, ulp / d_grain);
    if (offset == 0.0) EXPECT_LT(diff, 1e-3);
  }
}

// Exact equality of two states grain by grain (same order: the same kernels ran in the same order).
void expect_same_view_bits(const ParticleView& a, const ParticleView& b) {
  ASSERT_EQ(a.count, b.count);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.count; ++i)
    differ += a.id[i] != b.id[i] || a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.z[i] != b.z[i] ||
              a.vx[i] != b.vx[i] || a.vz[i] != b.vz[i] || a.wy[i] != b.wy[i];
  EXPECT_EQ(differ, 0u) << "grains whose state differs between the graph and the stepwise path";
}

// The step graph (one launch per advance, rebuilds decided on the device) against the stepwise path
// (one read back per step): the same kernels in the same order, so the same bits, in both precisions
// and for advance() runs of any length.
TEST(CudaBackend, StepGraphGivesTheStepwiseBits) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling();
  for (const char* precision : {"float", "double"}) {
    BackendOptions graph, stepwise;
    graph.precision = stepwise.precision = precision;
    stepwise.cuda_graph = false;
    auto a = make_backend("cuda", s, graph), b = make_backend("cuda", s, stepwise);
    for (std::uint64_t n : {1u, 2u, 7u, 64u, 500u, 1426u}) a->advance(n), b->advance(n);
    expect_same_view_bits(a->host_view(), b->host_view());
    EXPECT_EQ(a->counters().steps, 2000u);
    EXPECT_EQ(a->counters().neighbor_rebuilds, b->counters().neighbor_rebuilds);
    EXPECT_GT(a->counters().neighbor_rebuilds, 2u);
    EXPECT_GE(a->counters().graph_captures, 1u);
    EXPECT_EQ(b->counters().graph_captures, 0u);
    std::printf("%s: %llu rebuilds, %llu graph captures\n", precision,
                static_cast<unsigned long long>(a->counters().neighbor_rebuilds),
                static_cast<unsigned long long>(a->counters().graph_captures));
  }
}

// How a run is cut into advance() calls (the output schedule: statistics, checks, frames) does not change
// its bits: at a cut the closing half kick and the next opening one are two additions, as inside a call.
TEST(CudaBackend, HowARunIsCutIntoAdvanceCallsDoesNotChangeItsBits) {
  SKIP_WITHOUT_GPU();
  const Scene s = settling();
  for (const char* precision : {"float", "double"}) {
    auto whole = backend("cuda", s, precision), cut = backend("cuda", s, precision);
    whole->advance(2000);
    for (std::uint64_t n : {1u, 2u, 7u, 64u, 500u, 1426u}) cut->advance(n);
    expect_same_view_bits(whole->host_view(), cut->host_view());
    EXPECT_EQ(cut->counters().steps, 2000u);
  }
}

// With no headroom in the list, builds inside the graph overflow as the fill packs: the step is
// poisoned, the host grows the list and finishes it, and the run still gives the CPU's answer.
TEST(CudaBackend, ListOverflowInsideTheGraphIsRepaired) {
  SKIP_WITHOUT_GPU();
  // Spread the fill upwards (z × 1.6 from the bottom): the grains fall and pack, so grains gain
  // partners after the first build.
  Scene s = settling();
  for (auto& g : s.grains) g.position.z *= 1.6;
  BackendOptions tight;
  tight.precision = "double";
  tight.tight_list = true;
  auto gpu = make_backend("cuda", s, tight), cpu = backend("cpu", s);
  const std::uint64_t growths_at_start = gpu->counters().list_growths;
  gpu->advance(2000);
  cpu->advance(2000);
  std::printf("list growths: %llu at construction, %llu during 2000 steps\n",
              static_cast<unsigned long long>(growths_at_start),
              static_cast<unsigned long long>(gpu->counters().list_growths - growths_at_start));
  EXPECT_GT(gpu->counters().list_growths, growths_at_start) << "no overflow happened inside the graph";
  EXPECT_LT(max_position_difference(cpu->host_view(), gpu->host_view()), 1e-9);
}

}  // namespace
}  // namespace sg
