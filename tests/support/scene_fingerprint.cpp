#include "support/scene_fingerprint.h"

#include <cstdio>

namespace sg::test {

namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string vec(const Vec3d& v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); }

template <class T>
std::string list(const std::vector<T>& values) {
  std::string out;
  for (const T& v : values) out += num(static_cast<double>(v)) + " ";
  return out;
}

}  // namespace

std::map<std::string, std::string> scene_fingerprint(const Scene& s) {
  std::map<std::string, std::string> f;
  f["name"] = s.name;
  f["type"] = std::to_string(static_cast<int>(s.type));
  f["silo"] = std::to_string(s.silo);
  f["seed"] = std::to_string(s.seed);
  f["time.dt"] = num(s.dt), f["time.dt_fraction"] = num(s.dt_fraction), f["time.end_time"] = num(s.end_time);
  f["time.allow_unsafe_dt"] = std::to_string(s.allow_unsafe_dt);
  f["time.expected_impact_speed"] = num(s.expected_impact_speed);
  f["output.snapshot_every"] = num(s.snapshot_every), f["output.timeseries_every"] = num(s.timeseries_every);
  f["output.checkpoint_every"] = num(s.checkpoint_every.simulated) + " s, " + num(s.checkpoint_every.wall) + " s wall";
  f["physics.gravity"] = vec(s.gravity);
  f["physics.normal_force"] = std::to_string(static_cast<int>(s.normal_model));
  f["physics.neighbor_skin"] = num(s.neighbor_skin), f["physics.rebuild_trigger"] = num(s.rebuild_trigger);
  f["physics.rotation"] = std::to_string(s.rotation), f["physics.dimensions"] = std::to_string(s.dimensions);
  f["physics.removal_below_z"] = s.removal_below_z ? num(*s.removal_below_z) : "none";
  f["flow.steady_after"] = num(s.steady_after);
  const StatisticsSpec& st = s.statistics;
  f["statistics.enabled"] = std::to_string(st.enabled), f["statistics.sample_every"] = num(st.sample_every);
  f["statistics.cell_size"] = num(st.cell_size), f["statistics.epsilons"] = list(st.epsilons);
  f["statistics.epsilon"] = num(st.epsilon), f["statistics.level"] = num(st.level);
  f["statistics.height"] = num(st.height), f["statistics.min_samples"] = num(st.min_samples);
  f["statistics.contact_level"] = num(st.contact_level),
  f["statistics.acceleration_level"] = num(st.acceleration_level);
  const StabilitySpec& sb = s.stability;
  f["stability.enabled"] = std::to_string(sb.enabled), f["stability.check_every"] = num(sb.check_every);
  f["stability.max_overlap"] = num(sb.max_overlap), f["stability.domain_margin"] = num(sb.domain_margin);
  f["stability.speed_factor"] = num(sb.speed_factor), f["stability.energy_tolerance"] = num(sb.energy_tolerance);
  f["replicas.count"] = std::to_string(s.replicas.count), f["replicas.seeds"] = list(s.replicas.seeds);
  f["replicas.outlet_width"] = list(s.replicas.outlet_width), f["replicas.grain_count"] = list(s.replicas.grain_count);
  for (std::size_t i = 0; i < s.materials.size(); ++i) {
    const Material& m = s.materials[i];
    f["materials[" + std::to_string(i) + "]"] = m.name + " E " + num(m.youngs_modulus) + " nu " + num(m.poisson_ratio) +
                                                " rho " + num(m.density) + " e " + num(m.restitution) + " mu " +
                                                num(m.friction) + " rigid " + std::to_string(m.rigid);
  }
  f["pair_restitution"] = list(s.pair_restitution), f["pair_friction"] = list(s.pair_friction);
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const Wall<double>& w = s.walls[i];
    f["walls[" + std::to_string(i) + "]"] = std::to_string(static_cast<int>(w.kind)) + " at " + vec(w.origin) + " n " +
                                            vec(w.normal) + " u " + vec(w.axis_u) + " v " + vec(w.axis_v) + " half " +
                                            num(w.half_u) + " " + num(w.half_v) + " slot " + num(w.slot_half_width) +
                                            " " + std::to_string(w.slot_open) + " material " +
                                            std::to_string(w.material);
  }
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    const ExplicitGrain& g = s.grains[i];
    f["grains[" + std::to_string(i) + "]"] = vec(g.position) + " v " + vec(g.velocity) + " w " +
                                             vec(g.angular_velocity) + " r " + num(g.radius) + " material " +
                                             std::to_string(g.material);
  }
  f["outlet_wall"] = std::to_string(s.outlet_wall);
  if (s.hopper) {
    const HopperSpec& h = *s.hopper;
    const SizeDistribution& d = h.sizes;
    f["hopper.shape"] = std::to_string(static_cast<int>(h.shape));
    f["hopper.size"] = num(h.width) + " " + num(h.thickness) + " " + num(h.height) + " outlet " + num(h.outlet_width);
    f["hopper.grains"] = std::to_string(h.grain_count) + " material " + std::to_string(h.grain_material);
    f["hopper.sizes"] = std::to_string(static_cast<int>(d.kind)) + " " + num(d.diameter) + " " + num(d.min_diameter) +
                        " " + num(d.max_diameter) + " " + num(d.mean_diameter) + " " + num(d.std_diameter);
    f["hopper.materials"] = std::to_string(h.wall_material) + " " + std::to_string(h.bottom_material);
    f["hopper.fill"] = num(h.fill_spacing) + " lattice " + std::to_string(static_cast<int>(h.lattice));
    f["hopper.settle_time"] = num(h.settle_time);
    f["hopper.discharge"] = std::to_string(static_cast<int>(h.discharge)) + " removal_depth " + num(h.removal_depth);
    f["hopper.planar"] = std::to_string(h.planar);
  }
  return f;
}

}  // namespace sg::test
