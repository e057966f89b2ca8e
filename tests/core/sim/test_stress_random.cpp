// Random scenes with valid but extreme parameters (seeded): each loads and runs healthy, or is refused
// with a message (at load, or by a stability check naming what was exceeded). Never a crash, never a
// NaN that goes unreported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "core/scene/scene_loader.h"
#include "core/scene/toml_reader.h"
#include "core/sim/simulation.h"

namespace sg {
namespace {

// A box of planes with n grains at random non-overlapping spots, materials from decades of stiffness,
// density, restitution and friction, grain sizes over a decade, speeds up to 5 m/s, gravity on or off,
// dt up to the refusal limit.
std::string random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  auto log_uniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, u(rng)); };
  const double r_max = log_uniform(2e-4, 5e-3), r_min = r_max * (0.1 + 0.9 * u(rng));
  const double box = r_max * (8 + 20 * u(rng));
  std::ostringstream s;
  s.precision(17);
  s << "[scene]\ntype = \"particles\"\nseed = 3\n[time]\ndt_fraction = " << log_uniform(0.01, 0.5)
    << "\nend_time = 1.0\n[physics]\ngravity = [0.0, 0.0, " << (u(rng) < 0.5 ? -9.81 : 0.0) << "]\n"
    << "[[materials]]\nname = \"g\"\nyoungs_modulus = " << log_uniform(1e6, 2e11) << "\npoisson_ratio = "
    << -0.5 + 0.99 * u(rng) << "\ndensity = " << log_uniform(100, 20000) << "\nrestitution = " << 0.05 + 0.95 * u(rng)
    << "\nfriction = " << 2 * u(rng) << "\n[[materials]]\nname = \"w\"\nrigid = true\n";
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      double p[3] = {0, 0, 0}, n[3] = {0, 0, 0};
      p[k] = side ? box : 0.0, n[k] = side ? -1.0 : 1.0;
      s << "[[walls]]\ntype = \"plane\"\nmaterial = \"w\"\npoint = [" << p[0] << ", " << p[1] << ", " << p[2]
        << "]\nnormal = [" << n[0] << ", " << n[1] << ", " << n[2] << "]\n";
    }
  std::vector<std::pair<Vec3d, double>> placed;
  const int n = 2 + static_cast<int>(u(rng) * 60);
  for (int tries = 0; static_cast<int>(placed.size()) < n && tries < 20000; ++tries) {
    const double r = r_min + (r_max - r_min) * u(rng);
    const Vec3d x{r + (box - 2 * r) * u(rng), r + (box - 2 * r) * u(rng), r + (box - 2 * r) * u(rng)};
    bool free = true;
    for (const auto& [y, ry] : placed) free = free && glm::dot(x - y, x - y) > (r + ry) * (r + ry) * 1.0001;
    if (!free) continue;
    placed.push_back({x, r});
    s << "[[particles]]\nmaterial = \"g\"\nradius = " << r << "\nposition = [" << x.x << ", " << x.y << ", " << x.z
      << "]\nvelocity = [" << 5 * (2 * u(rng) - 1) << ", " << 5 * (2 * u(rng) - 1) << ", " << 5 * (2 * u(rng) - 1)
      << "]\nangular_velocity = [" << 100 * (2 * u(rng) - 1) << ", 0.0, 0.0]\n";
  }
  return s.str();
}

TEST(StressRandomScenes, RunHealthyOrAreRefusedWithAMessage) {
  std::mt19937_64 rng(20261213);
  int healthy = 0, refused_at_load = 0, stopped = 0;
  for (int k = 0; k < 40; ++k) {
    const std::string text = random_scene(rng);
    Scene scene;
    try {
      scene = load_scene_string(text, "random_" + std::to_string(k) + ".toml").scene;
    } catch (const SceneError& e) {
      ++refused_at_load;
      EXPECT_NE(std::string(e.what()).find("random_"), std::string::npos) << e.what();
      continue;
    }
    scene.stability.check_every = 20 * scene.dt;
    Simulation sim(scene, "cpu", BackendOptions{1, "", true});
    try {
      sim.run_until(std::min(scene.end_time, 3000 * scene.dt));
      sim.finish();
      ++healthy;
    } catch (const InstabilityError& e) {
      ++stopped;
      std::printf("random scene %d: stopped: %s\n", k, e.what());
      EXPECT_NE(e.report().issue, HealthIssue::None);
      EXPECT_GE(e.report().grain_id, 0) << e.what();
    }
  }
  std::printf("random scenes: %d healthy, %d refused at load, %d stopped by a check\n", healthy, refused_at_load, stopped);
  EXPECT_EQ(healthy + refused_at_load + stopped, 40);
  EXPECT_GT(healthy, 20);  // most valid scenes just run
}

}  // namespace
}  // namespace sg
