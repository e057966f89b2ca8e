// The 3D silo's walls on the GPU: the cylinder and the flat bottom with its round outlet (disc wall)
// against the CPU, in double, before and after the outlet opens. The scene is the test suite's small
// silo started as a touching lattice, so that in 3,000 steps grains press on the cylinder and on the
// bottom and the first ones fall through the hole; a CPU test checks that the scene does this, so that
// the GPU comparison cannot pass by never reaching those walls.
#include <gtest/gtest.h>

#include <cmath>

#include "core/backend/backend.h"
#include "core/io/atomic_file.h"
#include "core/scene/scene_loader.h"
#include "support/gpu_skip.h"
#include "support/paths.h"
#include "support/state_compare.h"

namespace sg {
namespace {

constexpr std::uint64_t kClosedSteps = 500;   // outlet closed, then opened
constexpr std::uint64_t kOpenSteps = 2500;    // ≈ 0.039 s at dt = 1.55e-5 s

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

std::unique_ptr<Backend> backend(const std::string& kind, const Scene& s) {
  BackendOptions opt;
  opt.threads = 2;
  opt.precision = kind == "cuda" ? "double" : "";
  return make_backend(kind, s, opt);
}

void run_silo(Backend& b, const Scene& s) {
  b.advance(kClosedSteps);
  b.set_slot_open(s.outlet_wall, true);
  b.advance(kOpenSteps);
}

TEST(CudaSiloScene, PressesOnTheCylinderAndDropsGrainsThroughTheHoleOnTheCpu) {
  const Scene s = touching_silo();
  ASSERT_GE(s.outlet_wall, 0);
  EXPECT_EQ(s.walls[s.outlet_wall].kind, WallKind::Disc);
  auto cpu = backend("cpu", s);
  run_silo(*cpu, s);
  const WallReach r = reach(s, cpu->host_view());
  std::printf("after %llu steps: %zu grains on the cylinder, %zu below the bottom\n",
              static_cast<unsigned long long>(kClosedSteps + kOpenSteps), r.on_cylinder, r.below_bottom);
  EXPECT_GE(r.on_cylinder, 10u);
  EXPECT_GE(r.below_bottom, 10u);
}

TEST(CudaSilo, CylinderAndRoundOutletMatchCpuInDouble) {
  SKIP_WITHOUT_GPU();
  const Scene s = touching_silo();
  auto cpu = backend("cpu", s), gpu = backend("cuda", s);
  cpu->advance(kClosedSteps);
  gpu->advance(kClosedSteps);
  const double closed = test::max_position_difference(cpu->host_view(), gpu->host_view());
  cpu->set_slot_open(s.outlet_wall, true);
  gpu->set_slot_open(s.outlet_wall, true);
  cpu->advance(kOpenSteps);
  gpu->advance(kOpenSteps);
  const double open = test::max_position_difference(cpu->host_view(), gpu->host_view());
  std::printf("silo: max |x_cpu - x_gpu| = %.3g d closed (%llu steps), %.3g d after %llu more steps open\n", closed,
              static_cast<unsigned long long>(kClosedSteps), open, static_cast<unsigned long long>(kOpenSteps));
  EXPECT_LT(closed, 1e-9);
  EXPECT_LT(open, 1e-9);
  const WallReach r = reach(s, gpu->host_view());
  EXPECT_GE(r.on_cylinder, 10u);
  EXPECT_GE(r.below_bottom, 10u);
}

}  // namespace
}  // namespace sg
