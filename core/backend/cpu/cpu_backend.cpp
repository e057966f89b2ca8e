#include "core/backend/cpu/cpu_backend.h"
#include "core/backend/pair_tables.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/physics/contact_law.h"
#include "core/physics/integrator.h"
#include "core/physics/wall.h"

namespace sg {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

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
    state_.mass[i] = scene.materials[g.material].density * 4.0 / 3.0 * kPi * g.radius * g.radius * g.radius;
    state_.material[i] = g.material;
    state_.id[i] = static_cast<std::int32_t>(i);
    dmax = std::max(dmax, 2.0 * g.radius);
  }
  skin_ = scene.neighbor_skin * dmax;
  trigger_ = scene.rebuild_trigger * skin_;

  grain_pairs_ = grain_pair_table<double>(scene);
  wall_pairs_ = wall_pair_table<double>(scene);
  wall_spring_.assign(n * walls_.size(), Vec3d{0, 0, 0});
  frictionless_ = opt.specialise && scene_is_frictionless(scene);
  rotation_ = scene.rotation;
  spinless_ = opt.specialise && !scene.rotation;
  planar_ = opt.specialise && scene.dimensions == 2;
  plane_y_ = n ? state_.y[0] : 0.0;
  reset_.assign(n, 0);
  rebuild();
  compute_forces();
}

void CpuBackend::rebuild() {
  rebuild_neighbor_list(state_, skin_, reset_, list_, grid_, threads_);
  x_ref_ = state_.x, y_ref_ = state_.y, z_ref_ = state_.z;
  std::fill(reset_.begin(), reset_.end(), 0);
  force_rebuild_ = false;
  ++counters_.neighbor_rebuilds;
}

void CpuBackend::compute_forces() {
  if (frictionless_) return planar_ ? compute_forces_as<false, false, true>() : compute_forces_as<false, false, false>();
  if (spinless_) return planar_ ? compute_forces_as<true, false, true>() : compute_forces_as<true, false, false>();
  planar_ ? compute_forces_as<true, true, true>() : compute_forces_as<true, true, false>();
}

// Each grain sums the forces of its own contacts in list order: no shared writes. Without friction
// only the normal force acts: no spring is read or written and spins do not enter. Without spin the
// torques are not summed. In a plane (every grain at y = plane_y_) the grain–grain geometry takes
// y = 0 for both grains — only differences enter, and they are exactly 0 in y — the walls the plane's y.
template <bool kFriction, bool kSpin, bool kPlanar>
void CpuBackend::compute_forces_as() {
  static_assert(kFriction || !kSpin, "the frictionless loop has no spin");
  ParticleState& s = state_;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  const std::size_t nw = walls_.size();
  const Vec3d no_spin{0, 0, 0};
  auto position = [&s](std::int64_t i) { return Vec3d{s.x[i], kPlanar ? 0.0 : s.y[i], s.z[i]}; };
  auto velocity = [&s](std::int64_t i) { return Vec3d{s.vx[i], kPlanar ? 0.0 : s.vy[i], s.vz[i]}; };
  auto spin = [&s, &no_spin](std::int64_t i) {
    if constexpr (!kSpin) return no_spin;
    else if constexpr (kPlanar) return Vec3d{0, s.wy[i], 0};
    else return Vec3d{s.wx[i], s.wy[i], s.wz[i]};
  };
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::int64_t i = 0; i < n; ++i) {
    const Vec3d xi = position(i), vi = velocity(i), wi = spin(i);
    const Vec3d xi_wall = kPlanar ? Vec3d{s.x[i], plane_y_, s.z[i]} : xi;
    const double ri = s.radius[i], mi = s.mass[i];
    const int mat_i = s.material[i];
    Vec3d force = mi * gravity_, torque{0, 0, 0};
    int contacts = 0;
    for (std::int64_t k = list_.offset[i]; k < list_.offset[i + 1]; ++k) {
      const std::int32_t j = list_.partner[k];
      ContactPoint<double> c;
      const PairMaterial<double>& pm = grain_pairs_[mat_i * n_materials_ + s.material[j]];
      if constexpr (!kFriction) {
        if (grain_grain_contact(xi, vi, no_spin, ri, mi, position(j), velocity(j), no_spin, s.radius[j], s.mass[j], c))
          force += hertz_normal_force(c, pm, clamp_normal_) * c.normal, ++contacts;
        continue;
      }
      if (!grain_grain_contact<double, kSpin>(xi, vi, wi, ri, mi, position(j), velocity(j), spin(j), s.radius[j],
                                              s.mass[j], c)) {
        list_.spring[k] = Vec3d{0, 0, 0};  // the contact opened: its history is dropped
        continue;
      }
      const auto f = hertz_mindlin(c, pm, list_.spring[k], dt_, clamp_normal_);
      force += f.force, ++contacts;
      if constexpr (kSpin) torque += f.torque;
    }
    for (std::size_t w = 0; w < nw; ++w) {
      ContactPoint<double> c;
      if constexpr (!kFriction) {
        if (grain_wall_contact(walls_[w], xi_wall, vi, no_spin, ri, mi, c))
          force += hertz_normal_force(c, wall_pairs_[mat_i * nw + w], clamp_normal_) * c.normal, ++contacts;
        continue;
      }
      Vec3d& spring = wall_spring_[i * nw + w];
      if (!grain_wall_contact<double, kSpin>(walls_[w], xi_wall, vi, wi, ri, mi, c)) {
        spring = Vec3d{0, 0, 0};
        continue;
      }
      const auto f = hertz_mindlin(c, wall_pairs_[mat_i * nw + w], spring, dt_, clamp_normal_);
      force += f.force, ++contacts;
      if constexpr (kSpin) torque += f.torque;
    }
    s.fx[i] = force.x, s.fy[i] = kPlanar ? 0.0 : force.y, s.fz[i] = force.z;
    s.tx[i] = kPlanar ? 0.0 : torque.x, s.ty[i] = torque.y, s.tz[i] = kPlanar ? 0.0 : torque.z;
    s.contacts[i] = contacts;
  }
}

void CpuBackend::kick(double half_dt) {
  const bool spins = !frictionless_ && !spinless_;
  if (spins) return planar_ ? kick_as<true, true>(half_dt) : kick_as<true, false>(half_dt);
  planar_ ? kick_as<false, true>(half_dt) : kick_as<false, false>(half_dt);
}

// Without spin ω is left as it is (torques are 0, or rotation is off); in a plane only v_x, v_z and
// ω_y change. With rotation off the general loop integrates ω with 1/I = 0: it stays as it was.
template <bool kSpin, bool kPlanar>
void CpuBackend::kick_as(double half_dt) {
  ParticleState& s = state_;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3d v{s.vx[i], s.vy[i], s.vz[i]}, w{s.wx[i], s.wy[i], s.wz[i]};
    const double inv_m = 1.0 / s.mass[i];
    const double inv_inertia = rotation_ ? 1.0 / sphere_inertia(s.mass[i], s.radius[i]) : 0.0;
    verlet_kick(v, w, Vec3d{s.fx[i], s.fy[i], s.fz[i]}, Vec3d{s.tx[i], s.ty[i], s.tz[i]}, inv_m, inv_inertia, half_dt);
    s.vx[i] = v.x, s.vz[i] = v.z;
    if constexpr (!kPlanar) s.vy[i] = v.y;
    if constexpr (kSpin) {
      s.wy[i] = w.y;
      if constexpr (!kPlanar) s.wx[i] = w.x, s.wz[i] = w.z;
    }
  }
}

double CpuBackend::drift_and_max_displacement2() { return planar_ ? drift_as<true>() : drift_as<false>(); }

template <bool kPlanar>
double CpuBackend::drift_as() {
  ParticleState& s = state_;
  const std::int64_t n = static_cast<std::int64_t>(s.size());
  double max_d2 = 0;
#pragma omp parallel for schedule(static) num_threads(threads_) reduction(max : max_d2)
  for (std::int64_t i = 0; i < n; ++i) {
    Vec3d x{s.x[i], s.y[i], s.z[i]};
    verlet_drift(x, Vec3d{s.vx[i], kPlanar ? 0.0 : s.vy[i], s.vz[i]}, dt_);
    s.x[i] = x.x, s.z[i] = x.z;
    if constexpr (!kPlanar) s.y[i] = x.y;
    const double dx = x.x - x_ref_[i], dy = kPlanar ? 0.0 : x.y - y_ref_[i], dz = x.z - z_ref_[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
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
  for (std::size_t k = 0; k < index.size(); ++k) {
    const std::size_t i = index[k];
    state_.x[i] = position[k].x, state_.y[i] = position[k].y, state_.z[i] = position[k].z;
    state_.vx[i] = state_.vy[i] = state_.vz[i] = 0;
    state_.wx[i] = state_.wy[i] = state_.wz[i] = 0;
    // A grain placed at a free spot feels only gravity until the next force evaluation.
    state_.fx[i] = state_.mass[i] * gravity_.x, state_.fy[i] = state_.mass[i] * gravity_.y;
    state_.fz[i] = state_.mass[i] * gravity_.z;
    state_.tx[i] = state_.ty[i] = state_.tz[i] = 0;
    state_.contacts[i] = 0;
    for (std::size_t w = 0; w < nw; ++w) wall_spring_[i * nw + w] = Vec3d{0, 0, 0};
    reset_[i] = 1;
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
