// The CUDA kernels specialised for rotation off and for 2D scenes (and frictionless 2D) against the CPU
// backend, and against the general kernels on the same GPU. Every test skips, with the reason, where no
// usable GPU is present (CI).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/backend/backend.h"
#include "core/scene/scene_loader.h"
#include "support/gpu_skip.h"
#include "support/paths.h"
#include "support/scene_samples.h"
#include "support/state_compare.h"

namespace sg {
namespace {

using test::max_position_difference;
using test::max_spin;
using test::same_values;

struct Variant {
  const char* name;
  bool rotation_off, planar, frictionless;
};

// The 2,000-grain settling hopper of the CPU-vs-CUDA tests, through the loader (so that its checks of
// [physics] apply): with rotation off, and/or in 2D (one row of 600 grains at y = W/2), and/or μ = 0.
Scene settling_variant(const Variant& v) {
  std::ifstream in(test::source_dir() + "/tests/data/scenes/settling_2000.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string toml = text.str();
  if (v.planar) toml = test::edited(toml, "count = 2000", "count = 600");
  toml += "\n[physics]\n";
  if (v.rotation_off) toml += "rotation = false\n";
  if (v.planar) toml += "dimensions = 2\n";
  Scene s = load_scene_string(toml, std::string("settling_2000 (") + v.name + ")").scene;
  if (v.frictionless) {
    for (auto& m : s.materials) m.friction = 0;
    for (auto& mu : s.pair_friction) mu = 0;
  }
  return s;
}

BackendOptions special_options(const std::string& precision, bool specialise = true, bool graph = true) {
  BackendOptions o;
  o.threads = 2;
  o.precision = precision;
  o.specialise = specialise;
  o.cuda_graph = graph;
  return o;
}

// Every grain exactly in the plane y = y0 (y, v_y, ω_x, ω_z as they started: y0 and 0), and the spins
// about y not all 0 when friction and rotation act.
void expect_in_plane(const ParticleView& v, double y0, bool spins_expected) {
  std::size_t off_plane = 0;
  double spin_y = 0;
  for (std::size_t i = 0; i < v.count; ++i) {
    off_plane += v.y[i] != y0 || v.vy[i] != 0.0 || v.wx[i] != 0.0 || v.wz[i] != 0.0;
    spin_y += std::abs(v.wy[i]);
  }
  EXPECT_EQ(off_plane, 0u) << "grains that left the plane y = " << y0;
  if (spins_expected) EXPECT_GT(spin_y, 0.0) << "friction did not act";
}

const Variant kRotationOff{"rotation off", true, false, false};
const Variant kPlanar{"2D", false, true, false};
const Variant kPlanarRotationOff{"2D, rotation off", true, true, false};
const Variant kPlanarFrictionless{"2D, frictionless", false, true, true};

// Each specialised kernel (double) against the CPU's general loop, with the tolerance of
// FrictionlessKernelMatchesCpu: what differs is the summation order (the GPU reorders grains by cell).
TEST(CudaSpecialisations, KernelsMatchTheCpu) {
  SKIP_WITHOUT_GPU();
  for (const Variant& v : {kRotationOff, kPlanar, kPlanarRotationOff, kPlanarFrictionless}) {
    const Scene s = settling_variant(v);
    ASSERT_EQ(s.rotation, !v.rotation_off);
    auto cpu = make_backend("cpu", s, special_options("", false)),
         gpu = make_backend("cuda", s, special_options("double"));
    ASSERT_EQ(gpu->name(), "cuda-double") << v.name;
    cpu->advance(1000);
    gpu->advance(1000);
    const ParticleView g = gpu->host_view();
    const double diff = max_position_difference(cpu->host_view(), g);
    std::printf("%s kernel vs CPU after 1000 steps: %.3g d (%zu grains, %llu rebuilds)\n", v.name, diff, g.count,
                static_cast<unsigned long long>(gpu->counters().neighbor_rebuilds));
    EXPECT_LT(diff, 1e-9) << v.name;
    EXPECT_GT(gpu->counters().neighbor_rebuilds, 1u) << v.name;
    if (v.rotation_off) EXPECT_EQ(max_spin(g), 0.0) << v.name << ": a spin changed with rotation off";
    if (v.planar) expect_in_plane(g, s.grains[0].position.y, !v.rotation_off && !v.frictionless);
  }
}

// On one GPU, in both precisions: the step graph and the stepwise path give the same bits for every
// variant (the same kernels in the same order). The specialised kernels give the general kernels'
// values to rounding: they leave out terms that are exactly 0 (spins, F_t), and nvcc fuses multiply-adds
// per instantiation, so a product rounded alone in one kernel may be fused in the other (on the CPU,
// without FMA, the loops are bit-equal: CpuSpecialisations). Which variants happen to come out bit-equal
// changes with unrelated code: on an H100 (2026-12-13) those without spin did and 2D with spin did not;
// on an H200 after the kick kernel gained its second half kick, the reverse. Measured on the H200 after
// 1,500 steps: at most 3.3e-14 d in double and 1.9e-5 d in float (the packing's chaos amplifies the
// last-bit differences in float).
TEST(CudaSpecialisations, KernelsGiveTheGeneralKernelsValues) {
  SKIP_WITHOUT_GPU();
  for (const Variant& v : {kRotationOff, kPlanarRotationOff, kPlanar, kPlanarFrictionless})
    for (const char* precision : {"float", "double"}) {
      const bool single = std::string(precision) == "float";
      const std::string what = std::string(v.name) + ", " + precision;
      const Scene s = settling_variant(v);
      auto special = make_backend("cuda", s, special_options(precision));
      auto general = make_backend("cuda", s, special_options(precision, false));
      auto stepwise = make_backend("cuda", s, special_options(precision, true, false));
      for (std::uint64_t n : {1u, 7u, 500u, 992u})
        for (Backend* b : {special.get(), general.get(), stepwise.get()}) b->advance(n);
      const ParticleView a = special->host_view(), g = general->host_view();
      EXPECT_TRUE(same_values(a, stepwise->host_view())) << what << ": stepwise path";
      const double diff = max_position_difference(a, g);
      std::printf("%s: specialised vs general kernels after 1500 steps: %.3g d\n", what.c_str(), diff);
      EXPECT_LT(diff, single ? 1e-3 : 1e-9) << what;
      EXPECT_GE(special->counters().graph_captures, 1u);
      if (v.rotation_off) EXPECT_EQ(max_spin(g), 0.0) << what << ": the general kernels changed a spin";
      // The plane as the GPU holds it (y0 rounded to float in float).
      const double y0 = single ? float(s.grains[0].position.y) : s.grains[0].position.y;
      if (v.planar) expect_in_plane(g, y0, !v.rotation_off && !v.frictionless);
    }
}

}  // namespace
}  // namespace sg
