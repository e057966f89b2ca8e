// The CPU backend's half-list force loop (cpu_forces.cpp) on a settled polydisperse hopper bed with
// velocities and spins: the forces and contact counts of grain_forces() over a full list (the CUDA
// backend's loop), up to the order of each grain's sum; and the same motion, torques included, when the
// grains are numbered the other way round, which hands each pair within a slab to its other grain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/backend/cpu/cpu_backend.h"
#include "core/backend/pair_tables.h"
#include "core/scene/scene_loader.h"
#include "support/paths.h"

namespace sg {
namespace {

// The settled grains as a scene of their own: its backend starts them with every spring at 0.
Scene settled_bed() {
  const Scene s = load_scene_file(test::source_dir() + "/tests/data/scenes/settling_2000.toml").scene;
  BackendOptions two;
  two.threads = 2;
  CpuBackend settling(s, two);
  settling.advance(8000);
  const ParticleView v = settling.host_view();
  Scene t = s;
  t.grains.clear();
  for (std::size_t i = 0; i < v.count; ++i)
    t.grains.push_back(ExplicitGrain{{v.x[i], v.y[i], v.z[i]},
                                     {v.vx[i], v.vy[i], v.vz[i]},
                                     {v.wx[i] + 3.0, v.wy[i] - 2.0, v.wz[i] + 1.0},  // spins that matter
                                     v.radius[i],
                                     v.material[i]});
  return t;
}

TEST(CpuForces, TheHalfListGivesTheForcesOfTheFullList) {
  const Scene t = settled_bed();
  BackendOptions two;
  two.threads = 2;
  CpuBackend half(t, two);
  const ParticleView v = half.host_view();
  const ParticleView got = half.host_view();

  // The full list and grain_forces() for every grain, from the same state and springs.
  ParticleState full;
  full.resize(v.count);
  double dmax = 0;
  for (std::size_t i = 0; i < v.count; ++i) {
    full.x[i] = got.x[i], full.y[i] = got.y[i], full.z[i] = got.z[i];
    full.vx[i] = got.vx[i], full.vy[i] = got.vy[i], full.vz[i] = got.vz[i];
    full.wx[i] = got.wx[i], full.wy[i] = got.wy[i], full.wz[i] = got.wz[i];
    full.radius[i] = got.radius[i], full.mass[i] = got.mass[i], full.material[i] = got.material[i];
    full.id[i] = got.id[i];
    dmax = std::max(dmax, 2 * got.radius[i]);
  }
  NeighborList list;
  CellGrid grid;
  rebuild_neighbor_list(full, t.neighbor_skin * dmax, std::vector<std::uint8_t>(v.count, 0), list, grid, 1);
  const std::vector<PairMaterial<double>> grain_pairs = grain_pair_table<double>(t);
  const std::vector<PairMaterial<double>> wall_pairs = wall_pair_table<double>(t);
  GrainForceModel<double> model;
  model.gravity = t.gravity, model.dt = t.dt, model.clamp_normal = t.normal_model == NormalForceModel::NonAttractive;
  model.n_materials = static_cast<int>(t.materials.size()), model.grain_pairs = grain_pairs.data();
  model.n_walls = static_cast<int>(t.walls.size()), model.walls = t.walls.data(), model.wall_pairs = wall_pairs.data();
  std::vector<Vec3d> wall_springs(v.count * t.walls.size(), Vec3d{0, 0, 0});
  const GrainArrays<double> g = grain_arrays(full);
  for (int i = 0; i < g.n; ++i)
    grain_forces<double, true, true, false>(g, i, list.row(i), {wall_springs.data() + i * t.walls.size(), 1}, model);

  int touching = 0;
  for (std::size_t i = 0; i < v.count; ++i) {
    const double scale = got.mass[i] * 9.81 + std::fabs(full.fx[i]) + std::fabs(full.fz[i]);
    EXPECT_NEAR(got.fx[i], full.fx[i], 1e-12 * scale) << "grain " << i;
    EXPECT_NEAR(got.fy[i], full.fy[i], 1e-12 * scale) << "grain " << i;
    EXPECT_NEAR(got.fz[i], full.fz[i], 1e-12 * scale) << "grain " << i;
    EXPECT_EQ(got.contacts[i], full.contacts[i]) << "grain " << i;
    touching += full.contacts[i];
  }
  EXPECT_GT(touching, 4000);  // a bed in contact, not a cloud
}

TEST(CpuForces, GrainsNumberedTheOtherWayMoveAlike) {
  const Scene t = settled_bed();
  Scene r = t;
  std::reverse(r.grains.begin(), r.grains.end());
  BackendOptions one;
  one.threads = 1;
  CpuBackend a(t, one), b(r, one);
  a.advance(3), b.advance(3);
  const ParticleView va = a.host_view(), vb = b.host_view();
  ASSERT_EQ(va.count, vb.count);
  double spin_change = 0;
  for (std::size_t i = 0, n = va.count; i < n; ++i) {
    const std::size_t k = n - 1 - i;
    const double w[3] = {va.wx[i], va.wy[i], va.wz[i]}, u[3] = {vb.wx[k], vb.wy[k], vb.wz[k]};
    const double w0[3] = {t.grains[i].angular_velocity.x, t.grains[i].angular_velocity.y,
                          t.grains[i].angular_velocity.z};
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(w[c], u[c], 1e-9 * (std::fabs(w[c]) + 1)) << "grain " << i << ", spin " << c;
      spin_change = std::max(spin_change, std::fabs(w[c] - w0[c]));
    }
    EXPECT_NEAR(va.vz[i], vb.vz[k], 1e-9 * (std::fabs(va.vz[i]) + 1e-3)) << "grain " << i;
  }
  EXPECT_GT(spin_change, 1e-2) << "the torques moved the spins";
}

}  // namespace
}  // namespace sg
