// The 3D silo's walls on the GPU: the cylinder and the flat bottom with its round outlet (disc wall)
// against the CPU, in double, before and after the outlet opens. The scene is the test suite's small
// silo started as a touching lattice, so that in 3,000 steps grains press on the cylinder and on the
// bottom and the first ones fall through the hole; a CPU test checks that the scene does this, so that
// the GPU comparison cannot pass by never reaching those walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/backend/backend.h"
#include "core/io/atomic_file.h"
#include "core/scene/scene_loader.h"
#include "support/gpu_skip.h"
#include "support/paths.h"
#include "support/state_compare.h"

namespace sg {
namespace {

constexpr std::uint64_t kSiloBlock = 500;  // steps between comparisons; the outlet opens after the first
constexpr int kSiloBlocks = 6;             // 3,000 steps ≈ 0.046 s at dt = 1.55e-5 s

Scene touching_silo() {
  std::string text;
  const std::string path = test::source_dir() + "/tests/data/scenes/small_silo.toml";
  if (!read_whole_file(path, text)) throw std::runtime_error(path + ": cannot read it");
  const std::string loose = "fill_spacing = 1.1";
  const auto at = text.find(loose);
  if (at == std::string::npos) throw std::runtime_error(path + ": no '" + loose + "' line to replace");
  text.replace(at, loose.size(), "fill_spacing = 1.0\nfill_lattice = \"staggered\"");
  return load_scene_string(text, "touching small_silo").scene;
}

const Wall<double>& wall_of_kind(const Scene& s, WallKind kind) {
  for (const auto& w : s.walls)
    if (w.kind == kind) return w;
  throw std::runtime_error("the silo has no wall of this kind");
}

// Grains within 1 % of a diameter of touching the cylinder, and grains whose centre is below the bottom.
struct WallReach {
  std::size_t on_cylinder = 0, below_bottom = 0;
};

WallReach reach(const Scene& s, const ParticleView& v) {
  const Wall<double>& cyl = wall_of_kind(s, WallKind::Cylinder);
  const Wall<double>& bottom = wall_of_kind(s, WallKind::Disc);
  WallReach r;
  for (std::size_t i = 0; i < v.count; ++i) {
    const Vec3d p{v.x[i], v.y[i], v.z[i]};
    const Vec3d rel = p - cyl.origin;
    const Vec3d radial = rel - glm::dot(rel, cyl.normal) * cyl.normal;
    if (glm::length(radial) > cyl.half_u - v.radius[i] * 1.02) ++r.on_cylinder;
    if (glm::dot(p - bottom.origin, bottom.normal) < 0) ++r.below_bottom;
  }
  return r;
}

std::unique_ptr<Backend> silo_backend(const std::string& kind, const Scene& s) {
  BackendOptions opt;
  opt.threads = 2;
  opt.precision = kind == "cuda" ? "double" : "";
  return make_backend(kind, s, opt);
}

// Runs a and b side by side in blocks of kBlock steps, the outlet opened after the first block, and
// returns the largest distance between the same grain of the two after each block, in d.
std::vector<double> divergence(Backend& a, Backend& b, const Scene& s) {
  std::vector<double> out;
  for (int k = 0; k < kSiloBlocks; ++k) {
    a.advance(kSiloBlock);
    b.advance(kSiloBlock);
    if (k == 0) a.set_slot_open(s.outlet_wall, true), b.set_slot_open(s.outlet_wall, true);
    out.push_back(test::max_position_difference(a.host_view(), b.host_view()));
  }
  return out;
}

// The chaos of the flow as a yardstick: the CPU against itself with every grain moved by one ulp of x
// (the GPU's contact sums round differently in every grain: another summation order, and nvcc's
// multiply-add contraction).
std::vector<double> one_ulp_divergence(const Scene& s) {
  Scene nudged = s;
  for (auto& g : nudged.grains) g.position.x = std::nextafter(g.position.x, 1.0);
  auto a = silo_backend("cpu", s), b = silo_backend("cpu", nudged);
  return divergence(*a, *b, s);
}

// A rounding grows past 1e-9 d once the outlet is open (the falling grains' collisions amplify it), so
// a GPU run cannot be held to 1e-9 d there: CudaSilo bounds it by this yardstick. The scene also
// reaches the walls under test.
TEST(CudaSiloScene, PressesOnTheCylinderAndDropsGrainsThroughTheHoleOnTheCpu) {
  const Scene s = touching_silo();
  ASSERT_GE(s.outlet_wall, 0);
  EXPECT_EQ(s.walls[s.outlet_wall].kind, WallKind::Disc);
  const std::vector<double> ulp = one_ulp_divergence(s);
  for (int k = 0; k < kSiloBlocks; ++k)
    std::printf("step %llu: one ulp grew to %.3g d\n", static_cast<unsigned long long>((k + 1) * kSiloBlock), ulp[k]);
  EXPECT_LT(ulp[0], 1e-10) << "the closed silo keeps a rounding small";
  EXPECT_GT(ulp.back(), 1e-9) << "the discharge amplifies a rounding";
  auto cpu = silo_backend("cpu", s), twin = silo_backend("cpu", s);
  divergence(*cpu, *twin, s);
  const WallReach r = reach(s, cpu->host_view());
  std::printf("after %llu steps: %zu grains on the cylinder, %zu below the bottom\n", static_cast<unsigned long long>(kSiloBlocks * kSiloBlock),
              r.on_cylinder, r.below_bottom);
  EXPECT_GE(r.on_cylinder, 10u);
  EXPECT_GE(r.below_bottom, 10u);
}

// CPU against GPU in double: within 1e-9 d while the divergence is tiny, and never more than what one ulp
// in every grain grows to on the CPU alone (measured on an H100, 2026-12-14, the end points: 6.1e-13 d
// after 500 steps closed, 1.29e-7 d after 2,500 more open, where the yardstick is 1.3e-11 and 1.2e-5 d).
// A wrong cylinder or hole would differ by a good part of an overlap (1e-3 d) the first time a grain met it.
TEST(CudaSilo, CylinderAndRoundOutletMatchCpuInDouble) {
  SKIP_WITHOUT_GPU();
  const Scene s = touching_silo();
  const std::vector<double> ulp = one_ulp_divergence(s);
  auto cpu = silo_backend("cpu", s), gpu = silo_backend("cuda", s);
  const std::vector<double> diff = divergence(*cpu, *gpu, s);
  for (int k = 0; k < kSiloBlocks; ++k) {
    std::printf("silo, step %llu: max |x_cpu - x_gpu| = %.3g d (one-ulp yardstick %.3g d)\n", static_cast<unsigned long long>((k + 1) * kSiloBlock),
                diff[k], ulp[k]);
    EXPECT_LT(diff[k], std::max(1e-9, ulp[k])) << "after " << (k + 1) * kSiloBlock << " steps";
  }
  EXPECT_LT(diff[0], 1e-9) << "closed";
  const WallReach r = reach(s, gpu->host_view());
  EXPECT_GE(r.on_cylinder, 10u);
  EXPECT_GE(r.below_bottom, 10u);
}

}  // namespace
}  // namespace sg
