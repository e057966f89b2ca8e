#include "core/sim/run_summary.h"

#include "core/version.h"

#include <nlohmann/json.hpp>

#include "core/io/json_text.h"

#include <cmath>
#include <cstdio>

#include "core/stats/arch.h"

namespace sg {

namespace {
std::vector<std::pair<std::string, double>> arch_heights_of(const Simulation& sim, int replica) {
  const FieldAccumulator* f = sim.fields(replica);
  if (!f || f->snapshots() == 0) return {};
  const Scene& sc = sim.scene(replica);
  const double g = std::sqrt(glm::dot(sc.gravity, sc.gravity));
  std::vector<std::pair<std::string, double>> out;
  for (const ArchResult& a : find_arches(*f, sc.statistics, 0.5 * sc.hopper->outlet_width, g))
    out.emplace_back(a.definition, a.arch ? a.height : std::nan(""));
  return out;
}
}  // namespace

RunSummary summarize_run(Simulation& sim, double wall_seconds, int threads, const std::vector<std::string>& warnings,
                         int replica) {
  RunSummary r;
  const Scene& sc = sim.scene(replica);
  if (sim.replica_count() > 1 || sc.replicas.count > 0) r.replica = replica;
  r.replicas = sim.replica_count();
  r.outlet_width = sc.hopper ? sc.hopper->outlet_width : 0.0;
  if (const ReplicaFailure* f = sim.failure(replica)) {
    r.unstable = true;
    r.instability = describe(f->report);
  }
  r.scene = sc.name;
  r.scene_file = sc.source_path;
  r.seed = sc.seed;
  r.backend = sim.backend().name();
  r.threads = threads;
  if (const ThreadTuner* t = sim.thread_tuner())
    r.threads_final = t->threads(), r.thread_probes = t->probes(), r.thread_changes = t->changes();
  r.grains = sim.initial_grains(replica);
  r.grains_final = static_cast<std::int64_t>(sim.replica_view(replica).count);
  r.steps = sim.steps();
  r.neighbor_rebuilds = sim.backend().counters().neighbor_rebuilds;
  r.dt = sc.dt;
  r.rayleigh_time = sim.time_step().rayleigh_time;
  r.contact_time = sim.time_step().contact_time;
  r.dt_over_rayleigh = sim.time_step().dt_over_rayleigh;
  r.simulated_time = static_cast<double>(sim.steps()) * sc.dt;
  r.wall_seconds = wall_seconds;
  r.step_seconds = sim.step_seconds();
  r.particle_steps_per_second = wall_seconds > 0 ? sim.particle_steps() / wall_seconds : 0.0;
  r.warnings = warnings;
  r.arch_heights = arch_heights_of(sim, replica);
  const auto& ts = sim.timeseries(replica);
  if (!ts.empty()) {
    r.discharged_grains = ts.back().discharged_grains;
    r.discharged_mass = ts.back().discharged_mass;
  }
  r.outlet_open_time = sim.outlet_open_time();
  if (r.outlet_open_time < 0) {
    r.flow_rate.note = sc.hopper ? "the outlet did not open before the end of the run" : "no outlet in this scene";
    return r;
  }
  // Nothing drives a discharge without gravity along the outlet's axis: a rate of 0 ± 0 would read as
  // a measured result.
  if (sc.hopper && !(std::abs(sc.gravity.z) > 0)) {
    r.flow_rate.note = "no gravity along the hopper's axis (physics.gravity z = 0): nothing drives the discharge";
    return r;
  }
  std::vector<double> t, m;
  double t_end = ts.empty() ? r.simulated_time : ts.back().time;  // an unstable replica's records end early
  const bool deleting = sc.hopper && !sim.recycling();            // as the run ends (the GUI may have switched it)
  for (const auto& row : ts) {
    if (deleting && row.time > r.outlet_open_time && 4 * row.grains_in_hopper < r.grains) {
      t_end = row.time;
      break;
    }
    t.push_back(row.time);
    m.push_back(row.discharged_mass);
  }
  r.flow_rate = estimate_flow_rate(t, m, r.outlet_open_time + sc.steady_after, t_end);
  r.steady = detect_steady_state(t, m, r.outlet_open_time, t_end);
  char line[256];
  if (!r.steady.found) {
    r.warnings.push_back("steady state: " + r.steady.note + "; the flow rate may not be the steady one");
  } else {
    if (r.steady.start > r.flow_rate.window_start + 1e-9) {
      std::snprintf(line, sizeof line,
                    "steady state: the flow-rate window starts at %.3f s (flow.steady_after = %.3g s) but the flow "
                    "is steady only from %.3f s; raise flow.steady_after to at least %.3g s",
                    r.flow_rate.window_start, sc.steady_after, r.steady.start, r.steady.start - r.outlet_open_time);
      r.warnings.push_back(line);
    }
    if (r.steady.drifting) {
      std::snprintf(line, sizeof line,
                    "steady state: the rate drifts, %.5g ± %.2g kg/s over [%.3f, %.3f] s against %.5g ± %.2g kg/s over "
                    "[%.3f, %.3f] s",
                    r.steady.first_half.rate, r.steady.first_half.uncertainty, r.steady.first_half.window_start,
                    r.steady.first_half.window_end, r.steady.second_half.rate, r.steady.second_half.uncertainty,
                    r.steady.second_half.window_start, r.steady.second_half.window_end);
      r.warnings.push_back(line);
    }
  }
  return r;
}

std::string summary_json(const RunSummary& s) {
  nlohmann::ordered_json j;
  j["sandglass_version"] = sandglass_version();
  j["scene"] = s.scene;
  put_path(j, "scene_file", s.scene_file);
  j["backend"] = s.backend;
  j["seed"] = s.seed;
  if (!s.run_id.empty()) j["run_id"] = s.run_id;
  j["status"] = s.interrupted ? "interrupted" : s.unstable ? "unstable" : "completed";
  if (!s.outputs_not_written.empty()) j["outputs_not_written"] = s.outputs_not_written;
  if (s.replica >= 0) {
    j["replica"] = s.replica;
    j["replicas"] = s.replicas;
    j["outlet_width_m"] = s.outlet_width;
    if (s.unstable) j["instability"] = s.instability;
  }
  if (s.resumed_from >= 0) j["resumed_from_s"] = s.resumed_from;
  j["threads"] = s.threads;
  if (s.threads_final > 0)
    j["threads_tuned"] = {{"final", s.threads_final}, {"probes", s.thread_probes}, {"changes", s.thread_changes}};
  j["grains"] = s.grains;
  j["grains_final"] = s.grains_final;
  j["steps"] = s.steps;
  j["dt_s"] = s.dt;
  j["dt_over_rayleigh_time"] = s.dt_over_rayleigh;
  j["rayleigh_time_s"] = s.rayleigh_time;
  j["contact_time_s"] = s.contact_time;
  j["simulated_time_s"] = s.simulated_time;
  j["wall_seconds"] = s.wall_seconds;
  j["step_seconds"] = s.step_seconds;
  j["particle_steps_per_second"] = s.particle_steps_per_second;
  j["neighbor_rebuilds"] = s.neighbor_rebuilds;
  j["discharged_grains"] = s.discharged_grains;
  j["discharged_mass_kg"] = s.discharged_mass;
  j["outlet_open_time_s"] = s.outlet_open_time >= 0 ? nlohmann::ordered_json(s.outlet_open_time) : nullptr;
  auto& f = j["mean_flow_rate"];
  f["valid"] = s.flow_rate.valid;
  f["kg_per_s"] = s.flow_rate.rate;
  f["uncertainty_kg_per_s"] = s.flow_rate.uncertainty;
  f["window_start_s"] = s.flow_rate.window_start;
  f["window_end_s"] = s.flow_rate.window_end;
  f["samples"] = s.flow_rate.samples;
  f["note"] = s.flow_rate.note;
  auto& st = j["steady_state"];
  st["detected"] = s.steady.found;
  st["criterion"] = s.steady.note;
  st["block_s"] = s.steady.block;
  if (s.steady.found) {
    st["start_s"] = s.steady.start;
    st["kg_per_s"] = s.steady.rate.rate;
    st["uncertainty_kg_per_s"] = s.steady.rate.uncertainty;
    st["window_end_s"] = s.steady.rate.window_end;
    st["first_half_kg_per_s"] = s.steady.first_half.rate;
    st["first_half_uncertainty_kg_per_s"] = s.steady.first_half.uncertainty;
    st["second_half_kg_per_s"] = s.steady.second_half.rate;
    st["second_half_uncertainty_kg_per_s"] = s.steady.second_half.uncertainty;
    st["drifting"] = s.steady.drifting;
    st["fixed_window_starts_before_steady_state"] = s.flow_rate.window_start < s.steady.start - 1e-9;
  }
  if (!s.arch_heights.empty()) {
    auto& a = j["arch_height_m"];
    for (const auto& [definition, h] : s.arch_heights)
      a[definition] = std::isfinite(h) ? nlohmann::ordered_json(h) : nullptr;
  }
  j["warnings"] = s.warnings;
  return json_file_text(j);
}

}  // namespace sg
