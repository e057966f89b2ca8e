#include "core/backend/cpu/cpu_backend.h"
#include "core/backend/pair_tables.h"
#include "core/backend/replica_layout.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/backend/grain_motion.h"
#include "core/physics/sphere.h"

namespace sg {

CpuBackend::CpuBackend(const Scene& scene, const BackendOptions& opt) : CpuBackend(std::vector<Scene>{scene}, opt) {}

CpuBackend::CpuBackend(const std::vector<Scene>& replicas, const BackendOptions& opt)
    : threads_(opt.threads > 0 ? opt.threads : omp_get_max_threads()) {
  if (replicas.empty()) throw std::invalid_argument("cpu backend: no replica");
  const Scene& s0 = replicas[0];
  n_materials_ = static_cast<int>(s0.materials.size());
  gravity_ = s0.gravity, dt_ = s0.dt;
  clamp_normal_ = s0.normal_model == NormalForceModel::NonAttractive;
  if (!(dt_ > 0)) throw std::runtime_error("cpu backend: the scene has no time step");
  grain_pairs_ = grain_pair_table<double>(s0);
  variant_ = choose_step_variant(s0, opt.specialise);
  check_replicas_share_physics(replicas, opt.specialise, "cpu");
  std::size_t n = 0;
  for (const Scene& s : replicas) n += s.grains.size();
  state_.resize(n);
  replica_of_.resize(n);
  int first = 0;
  for (const Scene& s : replicas) {
    add_replica(s, first);
    first += static_cast<int>(s.grains.size());
  }
  reset_.assign(n, 0);
  x_ref_.assign(n, 0), y_ref_.assign(n, 0), z_ref_.assign(n, 0);
  for (int r = 0; r < replica_count(); ++r) rebuild(r);
  compute_forces();
}

void CpuBackend::add_replica(const Scene& scene, int first) {
  Replica rep;
  rep.first = first, rep.count = static_cast<int>(scene.grains.size());
  double dmax = 0;
  for (int k = 0; k < rep.count; ++k) {
    const ExplicitGrain& g = scene.grains[k];
    const std::size_t i = static_cast<std::size_t>(first + k);
    state_.x[i] = g.position.x, state_.y[i] = g.position.y, state_.z[i] = g.position.z;
    state_.vx[i] = g.velocity.x, state_.vy[i] = g.velocity.y, state_.vz[i] = g.velocity.z;
    state_.wx[i] = g.angular_velocity.x, state_.wy[i] = g.angular_velocity.y, state_.wz[i] = g.angular_velocity.z;
    state_.radius[i] = g.radius;
    state_.mass[i] = sphere_mass(scene.materials[g.material].density, g.radius);
    state_.material[i] = g.material;
    state_.id[i] = k;
    replica_of_[i] = static_cast<std::int32_t>(replicas_.size());
    dmax = std::max(dmax, 2.0 * g.radius);
  }
  rep.skin = scene.neighbor_skin * dmax;
  rep.trigger = scene.rebuild_trigger * rep.skin;
  rep.walls = scene.walls;
  rep.wall_pairs = wall_pair_table<double>(scene);
  rep.wall_spring.assign(static_cast<std::size_t>(rep.count) * rep.walls.size(), Vec3d{0, 0, 0});
  rep.plane_y = rep.count ? scene.grains[0].position.y : 0.0;
  replicas_.push_back(std::move(rep));
}

std::size_t CpuBackend::replica_first(int r) const {
  if (r < 0 || r > replica_count()) throw std::out_of_range("replica_first: no such replica");
  return r == replica_count() ? state_.size() : static_cast<std::size_t>(replicas_[r].first);
}

GrainArrays<double> CpuBackend::grains() {
  GrainArrays<double> g = grain_arrays(state_);
  g.x_ref = x_ref_.data(), g.y_ref = y_ref_.data(), g.z_ref = z_ref_.data();
  g.reset = reset_.data();
  return g;
}

GrainForceModel<double> CpuBackend::force_model(const Replica& rep) const {
  GrainForceModel<double> p;
  p.gravity = gravity_, p.dt = dt_, p.clamp_normal = clamp_normal_;
  p.n_materials = n_materials_, p.grain_pairs = grain_pairs_.data();
  p.n_walls = static_cast<int>(rep.walls.size()), p.walls = rep.walls.data(), p.wall_pairs = rep.wall_pairs.data();
  p.plane_y = rep.plane_y;
  return p;
}

void CpuBackend::rebuild(int r) {
  Replica& rep = replicas_[r];
  const GrainArrays<double> g = slice_of(grains(), rep.first, rep.count);
  rebuild_half_list(g, rep.skin, rep.list, rep.slabs, rep.grid, threads_);
  put_records(r);
  rep.sums.resize(static_cast<std::size_t>(rep.count));
  std::copy_n(g.x, rep.count, g.x_ref), std::copy_n(g.y, rep.count, g.y_ref), std::copy_n(g.z, rep.count, g.z_ref);
  std::fill_n(g.reset, rep.count, 0);
  rep.force_rebuild = false;
  find_near_walls(r);
  ++counters_.neighbor_rebuilds;
}

void CpuBackend::put_records(int r) {
  Replica& rep = replicas_[r];
  const GrainArrays<double> g = slice_of(grains(), rep.first, rep.count);
  rep.rows.index(rep.list, threads_);
  with_motion_variant(variant_, [&](auto spin, auto planar) {
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int k = 0; k < rep.count; ++k)
      rep.rows.put<decltype(spin)::value, decltype(planar)::value>(g, k, rep.list.row_of[k], variant_.rotation);
  });
  blocks_stale_ = true;
}

namespace {

// Cuts the runs [0, work_before.size() − 1) into `blocks` runs of about equal work (work_before[t]: the
// work of runs before t), each at the boundary nearest its share; start gets blocks + 1 entries.
void cut_by_work(const std::vector<std::int64_t>& work_before, int blocks, std::vector<int>& start) {
  start.assign(static_cast<std::size_t>(blocks) + 1, 0);
  const std::int64_t total = work_before.back();
  for (int b = 1; b < blocks; ++b) {
    const std::int64_t goal = total * b / blocks;
    std::size_t t = std::lower_bound(work_before.begin(), work_before.end(), goal) - work_before.begin();
    if (t > 0 && (t == work_before.size() || goal - work_before[t - 1] < work_before[t] - goal)) --t;
    start[b] = std::max(static_cast<int>(t), start[b - 1]);
  }
  start[blocks] = static_cast<int>(work_before.size()) - 1;
}

}  // namespace

void CpuBackend::assign_blocks() {
  slab_order_.clear();
  // A slab's work, in about 3.4 ns units of one core of the 2-core EPYC (perf of the dense bed): a grain
  // (kicks, gravity, walls) 6, a list entry (the contact test) 1, a pair that touched at the last
  // evaluation (the law and the sums) 4 more.
  std::vector<std::int64_t> work_before{0}, pair_work_before[2] = {{0}, {0}};
  for (int p = 0; p < 2; ++p) phase_slabs_[p].clear();
  for (int r = 0; r < replica_count(); ++r) {
    const Replica& rep = replicas_[r];
    for (int s = 0; s < rep.slabs.count(); ++s) {
      const int q0 = rep.slabs.start[s], q1 = rep.slabs.start[s + 1];
      const std::int64_t e0 = rep.list.offset[q0], e1 = rep.list.offset[q1];
      std::int64_t touched = 0;
      for (std::int64_t e = e0; e < e1; ++e) touched += rep.rows.touched[e];
      const std::int64_t pairs = (e1 - e0) + 4 * touched;
      phase_slabs_[s % 2].push_back(static_cast<int>(slab_order_.size()));
      pair_work_before[s % 2].push_back(pair_work_before[s % 2].back() + pairs);
      slab_order_.push_back({r, s});
      work_before.push_back(work_before.back() + 6 * (q1 - q0) + pairs);
    }
  }
  // The grain loops follow one cut; each half of the pair loop its own, so that both halves, which
  // the team waits between, are shared evenly (the cuts lie a slab or two apart).
  const int blocks = std::max(threads_, 1);
  cut_by_work(work_before, blocks, block_start_);
  for (int p = 0; p < 2; ++p) cut_by_work(pair_work_before[p], blocks, phase_start_[p]);
  blocks_stale_ = false;
}

void CpuBackend::find_near_walls(int r) {
  Replica& rep = replicas_[r];
  const GrainArrays<double> g = slice_of(grains(), rep.first, rep.count);
  const GrainForceModel<double> model = force_model(rep);
  rep.near_walls.resize(static_cast<std::size_t>(rep.count));
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int k = 0; k < rep.count; ++k)
    rep.near_walls[k] = walls_within(model, Vec3d{g.x_ref[k], g.y_ref[k], g.z_ref[k]}, g.radius[k], rep.skin);
}

void CpuBackend::kick(double half_dt) {
  const GrainArrays<double> g = grains();
  const bool rotation = variant_.rotation;
  if (blocks_stale_) assign_blocks();
  with_motion_variant(variant_, [&](auto spin, auto planar) {
#pragma omp parallel num_threads(threads_)
    for (int b = omp_get_thread_num(); b < threads_; b += omp_get_num_threads())
      for_grains_of_block(b, [&](int i, Replica&, int, int) {
        kick_grain<double, decltype(spin)::value, decltype(planar)::value>(g, i, half_dt, 1, rotation);
      });
  });
}

// Kicks every grain `half_kicks` half kicks (the closing one of the step before, where it is 2, and
// the opening one of this step) and drifts it; max_d2[r] gets the largest squared displacement since
// replica r's last rebuild. One pass over the grains where a kick loop and a drift loop took two, with
// the same bits (kick_grain keeps two half kicks two additions).
void CpuBackend::kick_drift(double half_dt, int half_kicks, bool from_sums, std::vector<double>& max_d2) {
  const GrainArrays<double> g = grains();
  const int replicas = replica_count();
  const double dt = dt_;
  max_d2.assign(replicas, 0.0);
  if (blocks_stale_) assign_blocks();
  with_motion_variant(variant_, [&](auto spin, auto planar) {
    constexpr bool kSpin = decltype(spin)::value, kPlanar = decltype(planar)::value;
#pragma omp parallel num_threads(threads_)
    {
      // This thread's largest displacement of each replica (a run of slabs is replica after replica),
      // in a local until the replica changes: a shared line written at every grain would move
      // between the cores at every grain.
      std::vector<double> mine(replicas, 0.0);
      int r_now = 0;
      double m = 0;
      for (int b = omp_get_thread_num(); b < threads_; b += omp_get_num_threads())
        for_grains_of_block(b, [&](int i, Replica& rep, int, int q) {
          // The forces of the sums, or of the arrays (the first step of an advance: a command may have
          // changed them), and the inverse mass kept in the grain's record.
          const RowGrain& rec = rep.rows.grain[q];
          const InverseMass<double> inv{rec.inverse_mass, rec.inverse_inertia};
          const Vec3d f = from_sums ? rep.sums[q].force : Vec3d{g.fx[i], g.fy[i], g.fz[i]};
          const Vec3d t = from_sums ? rep.sums[q].torque : Vec3d{g.tx[i], g.ty[i], g.tz[i]};
          const Vec3d v = kick_grain<double, kSpin, kPlanar>(g, i, f, t, inv, half_dt, half_kicks);
          const double d2 = drift_grain<double, kPlanar>(g, i, v, dt);
          rep.rows.put_motion<kSpin, kPlanar>(g, i, q);  // for the pair loop, unless a rebuild reorders the rows
          if (replica_of_[i] != r_now) mine[r_now] = std::max(mine[r_now], m), r_now = replica_of_[i], m = 0;
          m = std::max(m, d2);
        });
      if (replicas > 0) mine[r_now] = std::max(mine[r_now], m);
#pragma omp critical(sg_cpu_drift_max)
      for (int r = 0; r < replicas; ++r) max_d2[r] = std::max(max_d2[r], mine[r]);
    }
  });
}

void CpuBackend::advance(std::uint64_t steps) {
  const double half_dt = 0.5 * dt_;
  std::vector<double> max_d2;
  for (std::uint64_t k = 0; k < steps; ++k) {
    // The closing half kick of step k − 1 (with the forces of its end) joins the opening one of step k.
    // Its forces are in the sums (compute_forces below stores them in the arrays only at the end).
    kick_drift(half_dt, k == 0 ? 1 : 2, k > 0, max_d2);
    // A replica rebuilds once any of its grains has moved more than its trigger (half the skin by
    // default: until then no pair can have come into contact unlisted).
    for (int r = 0; r < replica_count(); ++r) {
      const Replica& rep = replicas_[r];
      if (rep.force_rebuild || max_d2[r] > rep.trigger * rep.trigger) rebuild(r);
    }
    compute_forces(k + 1 == steps);
    time_ += dt_;
    ++counters_.steps;
  }
  if (steps > 0) kick(half_dt);  // the last step's closing half kick
}

void CpuBackend::set_slot_open(int wall, bool open) {
  if (wall < 0 || wall >= static_cast<int>(replicas_[0].walls.size()))
    throw std::out_of_range("set_slot_open: no such wall");
  // The new geometry acts from the next force evaluation on. Forces are not re-evaluated here: that
  // would advance every tangential spring a second time in this step.
  for (Replica& rep : replicas_)
    if (wall < static_cast<int>(rep.walls.size())) rep.walls[wall].slot_open = open;
  // A closing slot puts its plate under the grains above it: the walls each grain can touch again.
  for (int r = 0; r < replica_count(); ++r) find_near_walls(r);
}

void CpuBackend::relocate_grains(const std::vector<std::size_t>& index, const std::vector<Vec3d>& position) {
  const GrainArrays<double> g = grains();
  for (std::size_t k = 0; k < index.size(); ++k) {
    const std::size_t i = index[k];
    Replica& rep = replicas_[replica_of_[i]];
    const std::size_t nw = rep.walls.size();
    relocate_grain(g, static_cast<int>(i), position[k], gravity_, rep.wall_spring.data() + (i - rep.first) * nw, 1,
                   static_cast<int>(nw));
    rep.force_rebuild = true;
  }
}

void CpuBackend::remove_grains(const std::vector<char>& keep) {
  if (keep.size() != state_.size()) throw std::invalid_argument("remove_grains: one keep flag per grain");
  std::vector<int> losing;
  int first = 0;
  for (int r = 0; r < replica_count(); ++r) {
    Replica& rep = replicas_[r];
    const std::size_t nw = rep.walls.size();
    // Compact the old list's rows alongside the state so that springs can still be matched by id.
    NeighborList old;
    old.offset.push_back(0);
    std::vector<Vec3d> springs;
    for (int k = 0; k < rep.count; ++k) {
      if (!keep[rep.first + k]) continue;
      const std::int64_t begin = rep.list.row_begin(k), end = begin + rep.list.row_count(k);
      for (std::int64_t e = begin; e < end; ++e) {
        old.partner.push_back(0);
        old.partner_id.push_back(rep.list.partner_id[e]);
        old.spring.push_back(rep.list.spring[e]);
      }
      old.offset.push_back(static_cast<std::int64_t>(old.partner.size()));
      for (std::size_t w = 0; w < nw; ++w) springs.push_back(rep.wall_spring[k * nw + w]);
    }
    const int kept = static_cast<int>(old.offset.size()) - 1;
    if (kept != rep.count) {
      rep.list = std::move(old);
      rep.wall_spring = std::move(springs);
      losing.push_back(r);
    }
    rep.first = first, rep.count = kept;
    first += kept;
  }
  state_.compact(keep);
  auto compact = [&keep](auto& a) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (keep[i]) a[out++] = a[i];
    a.resize(out);
  };
  compact(replica_of_), compact(x_ref_), compact(y_ref_), compact(z_ref_), compact(reset_);
  for (int r : losing) {
    std::fill_n(reset_.begin() + replicas_[r].first, replicas_[r].count, 0);
    rebuild(r);
  }
}

std::vector<HealthReport> CpuBackend::check_replica_health(const std::vector<HealthLimits>& limits,
                                                           const std::vector<char>& active) {
  if (static_cast<int>(limits.size()) != replica_count() || static_cast<int>(active.size()) != replica_count())
    throw std::invalid_argument("check_replica_health: limits and an active flag per replica");
  const ParticleView all = host_view();
  std::vector<HealthReport> out(replicas_.size());
  for (int r = 0; r < replica_count(); ++r)
    if (active[r])
      out[r] = scan_health(slice_of(all, replicas_[r].first, replicas_[r].count), replicas_[r].list, limits[r],
                           threads_);
  return out;
}

HealthReport CpuBackend::check_health(const HealthLimits& limits) {
  const std::vector<HealthReport> each = check_replica_health(std::vector<HealthLimits>(replicas_.size(), limits),
                                                              std::vector<char>(replicas_.size(), 1));
  HealthReport total;
  bool failed = false;
  for (const HealthReport& r : each) {
    if (!failed && !r.ok()) {
      const double ke = total.kinetic_energy, pe = total.potential_energy, m = total.total_mass;
      const std::int32_t fid = total.fastest_id;
      const double fs = total.fastest_speed;
      const Vec3d fp = total.fastest_position;
      total = r, failed = true;
      total.kinetic_energy += ke, total.potential_energy += pe, total.total_mass += m;
      total.fastest_id = fid, total.fastest_speed = fs, total.fastest_position = fp;
    } else {
      total.kinetic_energy += r.kinetic_energy, total.potential_energy += r.potential_energy;
      total.total_mass += r.total_mass;
    }
    if (r.fastest_speed > total.fastest_speed || total.fastest_id < 0) {
      total.fastest_id = r.fastest_id, total.fastest_speed = r.fastest_speed;
      total.fastest_position = r.fastest_position;
    }
  }
  return total;
}

}  // namespace sg
