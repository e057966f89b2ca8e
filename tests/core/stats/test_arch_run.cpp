// The free-fall arch from real (short) hopper runs: the fields have the right signs, the arch spans the
// outlet, and it is higher for a wider outlet.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/scene/scene_loader.h"
#include "core/sim/simulation.h"
#include "core/stats/arch.h"
#include "support/paths.h"

namespace sg {
namespace {

// small_hopper.toml with 900 grains (a bed ~10 D0 deep) and outlet width D0 (m), run for 0.9 s
// (settled 0.15 s, fields from 0.25 s on).
struct HopperOutletRun {
  Scene scene;
  std::unique_ptr<Simulation> sim;
};
HopperOutletRun run_with_outlet(const std::string& outlet) {
  std::ifstream in(test::source_dir() + "/tests/data/scenes/small_hopper.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  s.replace(s.find("outlet_width = 0.024"), 20, "outlet_width = " + outlet);
  s.replace(s.find("count = 500"), 11, "count = 900");
  HopperOutletRun r;
  r.scene = load_scene_string(s, "small_hopper.toml").scene;
  r.scene.end_time = 0.9;
  BackendOptions opt;
  opt.threads = 2;
  r.sim = std::make_unique<Simulation>(r.scene, "cpu", opt);
  r.sim->run_until(r.scene.end_time);
  return r;
}

TEST(ArchRun, FieldsHaveTheRightSignsAndTheArchGrowsWithTheOutlet) {
  double heights[2], velocity_heights[2];
  const char* outlets[2] = {"0.016", "0.024"};  // 4 d and 6 d
  for (int o = 0; o < 2; ++o) {
    const HopperOutletRun r = run_with_outlet(outlets[o]);
    const FieldAccumulator* f = r.sim->fields();
    ASSERT_NE(f, nullptr);
    ASSERT_GT(f->snapshots(), 100u);
    const FieldGrid& g = f->grid();
    const double half = 0.5 * r.scene.hopper->outlet_width;
    // Downward flow above the outlet.
    const int centre = static_cast<int>(std::floor(-g.u0 / g.cell));
    const int just_above = static_cast<int>(std::floor((0.5 * g.cell - g.z0) / g.cell));
    // Beside the outlet, on the bottom: the stagnant zone.
    const int beside = static_cast<int>(std::floor((half + 3 * g.cell - g.u0) / g.cell));
    EXPECT_LT(f->cell(centre, just_above).vz, -0.05) << "D0 = " << outlets[o];
    // Free-falling grains are most common just above the outlet.
    const int e = 1;  // ε = 0.1
    EXPECT_GT(f->cell(centre, just_above).free_fall[e], 0.5) << "D0 = " << outlets[o];
    EXPECT_LT(f->cell(beside, just_above).free_fall[e], 0.2) << "D0 = " << outlets[o];
    EXPECT_GT(std::abs(f->cell(centre, just_above).vz), 5 * std::abs(f->cell(beside, just_above).vz));
    // The arch spans the outlet.
    const auto arches = find_arches(*f, r.scene.statistics, half, 9.81);
    ASSERT_TRUE(arches[0].arch.has_value()) << "no free-fall arch for D0 = " << outlets[o];
    double xmin = 1, xmax = -1;
    for (const auto& p : arches[0].arch->points) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    EXPECT_LE(xmin, -0.8 * half);
    EXPECT_GE(xmax, 0.8 * half);
    heights[o] = arches[0].height;
    EXPECT_GT(heights[o], 0.0);
    // How the contour moves with ε: a larger ε counts more grains as free-falling in every cell, so the
    // iso-line rises; the arch at the scene's ε is the free-fall arch.
    const auto by_eps = free_fall_arches_by_epsilon(*f, r.scene.statistics, half);
    ASSERT_EQ(by_eps.size(), f->epsilons().size());
    for (std::size_t k = 0; k < by_eps.size(); ++k) {
      ASSERT_TRUE(by_eps[k].arch.has_value()) << by_eps[k].definition << ", D0 = " << outlets[o];
      if (f->epsilons()[k] == r.scene.statistics.epsilon) EXPECT_DOUBLE_EQ(by_eps[k].height, heights[o]);
      if (k > 0) EXPECT_GE(by_eps[k].height, by_eps[k - 1].height - 1e-12) << by_eps[k].definition;
      std::printf("D0 = %s m: %s h = %.4g m\n", outlets[o], by_eps[k].definition.c_str(), by_eps[k].height);
    }
    // The velocity-field arch: the mean flow accelerates at nearly |g| just above the outlet centre and
    // hardly at all in the stagnant zone beside it; its arch spans the outlet too.
    const Grid2D accel = mean_flow_acceleration(*f, r.scene.statistics.min_samples, 9.81);
    const int ai = static_cast<int>(std::floor(-accel.x0 / accel.cell));
    const int ab = static_cast<int>(std::floor((half + 3 * g.cell - accel.x0) / accel.cell));
    EXPECT_GT(accel.at(ai, just_above), 0.5) << "D0 = " << outlets[o];
    EXPECT_LT(std::abs(accel.at(ab, just_above + 1)), 0.2) << "D0 = " << outlets[o];
    ASSERT_EQ(arches[2].definition, "velocity");
    ASSERT_TRUE(arches[2].arch.has_value()) << "no velocity arch for D0 = " << outlets[o];
    velocity_heights[o] = arches[2].height;
    EXPECT_GT(velocity_heights[o], 0.0);
    std::printf("D0 = %s m: free-fall arch h = %.4g m (h/D0 = %.3f), velocity arch h = %.4g m (h/D0 = %.3f)\n",
                outlets[o], heights[o], heights[o] / r.scene.hopper->outlet_width, velocity_heights[o],
                velocity_heights[o] / r.scene.hopper->outlet_width);
  }
  EXPECT_GT(heights[1], heights[0]);
  EXPECT_GT(velocity_heights[1], velocity_heights[0]);
}

}  // namespace
}  // namespace sg
