#include "core/backend/cpu/cpu_backend.h"
#include "core/backend/pair_tables.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/backend/grain_motion.h"
#include "core/physics/sphere.h"

namespace sg {

CpuBackend::CpuBackend(const Scene& scene, const BackendOptions& opt)
    : walls_(scene.walls),
      n_materials_(static_cast<int>(scene.materials.size())),
      gravity_(scene.gravity),
      dt_(scene.dt),
      clamp_normal_(scene.normal_model == NormalForceModel::NonAttractive),
      threads_(opt.threads > 0 ? opt.threads : omp_get_max_threads()) {
  if (!(dt_ > 0)) throw std::runtime_error("cpu backend: the scene has no time step");
  const std::size_t n = scene.grains.size();
  state_.resize(n);
  double dmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ExplicitGrain& g = scene.grains[i];
    state_.x[i] = g.position.x, state_.y[i] = g.position.y, state_.z[i] = g.position.z;
    state_.vx[i] = g.velocity.x, state_.vy[i] = g.velocity.y, state_.vz[i] = g.velocity.z;
    state_.wx[i] = g.angular_velocity.x, state_.wy[i] = g.angular_velocity.y, state_.wz[i] = g.angular_velocity.z;
    state_.radius[i] = g.radius;
    state_.mass[i] = sphere_mass(scene.materials[g.material].density, g.radius);
    state_.material[i] = g.material;
    state_.id[i] = static_cast<std::int32_t>(i);
    dmax = std::max(dmax, 2.0 * g.radius);
  }
  skin_ = scene.neighbor_skin * dmax;
  trigger_ = scene.rebuild_trigger * skin_;

  grain_pairs_ = grain_pair_table<double>(scene);
  wall_pairs_ = wall_pair_table<double>(scene);
  wall_spring_.assign(n * walls_.size(), Vec3d{0, 0, 0});
  variant_ = choose_step_variant(scene, opt.specialise);
  plane_y_ = n ? state_.y[0] : 0.0;
  reset_.assign(n, 0);
  rebuild();
  compute_forces();
}

GrainArrays<double> CpuBackend::grains() {
  ParticleState& s = state_;
  GrainArrays<double> g;
  g.n = static_cast<int>(s.size());
  g.x = s.x.data(), g.y = s.y.data(), g.z = s.z.data();
  g.vx = s.vx.data(), g.vy = s.vy.data(), g.vz = s.vz.data();
  g.wx = s.wx.data(), g.wy = s.wy.data(), g.wz = s.wz.data();
  g.fx = s.fx.data(), g.fy = s.fy.data(), g.fz = s.fz.data();
  g.tx = s.tx.data(), g.ty = s.ty.data(), g.tz = s.tz.data();
  g.radius = s.radius.data(), g.mass = s.mass.data();
  g.material = s.material.data(), g.id = s.id.data(), g.contacts = s.contacts.data();
  g.x_ref = x_ref_.data(), g.y_ref = y_ref_.data(), g.z_ref = z_ref_.data();
  g.reset = reset_.data();
  return g;
}

GrainForceModel<double> CpuBackend::force_model() const {
  GrainForceModel<double> p;
  p.gravity = gravity_, p.dt = dt_, p.clamp_normal = clamp_normal_;
  p.n_materials = n_materials_, p.grain_pairs = grain_pairs_.data();
  p.n_walls = static_cast<int>(walls_.size()), p.walls = walls_.data(), p.wall_pairs = wall_pairs_.data();
  p.plane_y = plane_y_;
  return p;
}

void CpuBackend::rebuild() {
  rebuild_neighbor_list(state_, skin_, reset_, list_, grid_, threads_);
  x_ref_ = state_.x, y_ref_ = state_.y, z_ref_ = state_.z;
  std::fill(reset_.begin(), reset_.end(), 0);
  force_rebuild_ = false;
  ++counters_.neighbor_rebuilds;
}

// Every grain runs grain_forces() on its own row of the list (rows packed one after another) and its
// own wall springs (n_walls consecutive): no shared writes, bit-identical for any thread count.
void CpuBackend::compute_forces() {
  const GrainArrays<double> g = grains();
  const GrainForceModel<double> model = force_model();
  const int nw = model.n_walls;
  with_force_variant(variant_, [&](auto friction, auto spin, auto planar) {
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < g.n; ++i)
      grain_forces<double, decltype(friction)::value, decltype(spin)::value, decltype(planar)::value>(
          g, i, list_.row(i), {wall_spring_.data() + static_cast<std::size_t>(i) * nw, 1}, model);
  });
}

void CpuBackend::kick(double half_dt) {
  const GrainArrays<double> g = grains();
  const bool rotation = variant_.rotation;
  with_motion_variant(variant_, [&](auto spin, auto planar) {
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int i = 0; i < g.n; ++i)
      kick_grain<double, decltype(spin)::value, decltype(planar)::value>(g, i, half_dt, 1, rotation);
  });
}

double CpuBackend::drift_and_max_displacement2() {
  const GrainArrays<double> g = grains();
  double max_d2 = 0;
  with_motion_variant(variant_, [&](auto, auto planar) {
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : max_d2)
    for (int i = 0; i < g.n; ++i)
      max_d2 = std::max(max_d2,
                        drift_grain<double, decltype(planar)::value>(g, i, velocity_of<decltype(planar)::value>(g, i),
                                                                     dt_));
  });
  return max_d2;
}

void CpuBackend::advance(std::uint64_t steps) {
  const double half_dt = 0.5 * dt_;
  for (std::uint64_t k = 0; k < steps; ++k) {
    kick(half_dt);
    const double max_d2 = drift_and_max_displacement2();
    // Rebuild once any grain has moved more than the trigger (half the skin by default: until then no
    // pair can have come into contact unlisted).
    if (force_rebuild_ || max_d2 > trigger_ * trigger_) rebuild();
    compute_forces();
    kick(half_dt);
    time_ += dt_;
    ++counters_.steps;
  }
}

void CpuBackend::set_slot_open(int wall, bool open) {
  if (wall < 0 || wall >= static_cast<int>(walls_.size())) throw std::out_of_range("set_slot_open: no such wall");
  // The new geometry acts from the next force evaluation on. Forces are not re-evaluated here: that
  // would advance every tangential spring a second time in this step.
  walls_[wall].slot_open = open;
}

void CpuBackend::relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) {
  const std::size_t nw = walls_.size();
  const GrainArrays<double> g = grains();
  for (std::size_t k = 0; k < index.size(); ++k) {
    const std::size_t i = index[k];
    relocate_grain(g, static_cast<int>(i), position[k], gravity_, wall_spring_.data() + i * nw, 1,
                   static_cast<int>(nw));
  }
  if (!index.empty()) force_rebuild_ = true;
}

void CpuBackend::remove_grains(const std::vector<char>& keep) {
  const std::size_t n = state_.size(), nw = walls_.size();
  // Compact the old list's rows alongside the state so that springs can still be matched by id.
  NeighborList old;
  old.offset.push_back(0);
  std::vector<Vec3d> springs;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    for (std::int64_t k = list_.offset[i]; k < list_.offset[i + 1]; ++k) {
      old.partner.push_back(0);
      old.partner_id.push_back(list_.partner_id[k]);
      old.spring.push_back(list_.spring[k]);
    }
    old.offset.push_back(static_cast<std::int64_t>(old.partner.size()));
    for (std::size_t w = 0; w < nw; ++w) springs.push_back(wall_spring_[i * nw + w]);
  }
  state_.compact(keep);
  wall_spring_ = std::move(springs);
  list_ = std::move(old);
  reset_.assign(state_.size(), 0);
  rebuild();
}

}  // namespace sg
