#include "core/sim/replica_output.h"

#include <nlohmann/json.hpp>

#include "core/io/json_text.h"
#include "core/io/output_writes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/io/atomic_file.h"
#include "core/version.h"

namespace sg {

std::string replica_dir_name(int r) {
  char name[32];
  std::snprintf(name, sizeof name, "replica_%03d", r);
  return name;
}

EnsembleMean ensemble_mean(const std::vector<double>& samples) {
  EnsembleMean m;
  m.n = static_cast<int>(samples.size());
  if (m.n == 0) return m;
  for (double v : samples) m.mean += v;
  m.mean /= m.n;
  if (m.n < 2) return m;
  double ss = 0;
  for (double v : samples) ss += (v - m.mean) * (v - m.mean);
  m.error = std::sqrt(ss / (m.n - 1) / m.n);
  return m;
}

namespace {
double arch_height(const RunSummary& s, const std::string& definition) {
  for (const auto& [d, h] : s.arch_heights)
    if (d == definition) return h;
  return std::nan("");
}
const char* kArchDefinitions[] = {"free_fall", "contact_number", "velocity"};

// A replica's row: stopped by a stability check, stopped with the run by a signal, or run to the end.
const char* replica_status(const RunSummary& s) {
  return s.unstable ? "unstable" : s.interrupted ? "interrupted" : "completed";
}

nlohmann::ordered_json mean_json(const EnsembleMean& m) {
  nlohmann::ordered_json j;
  j["mean"] = m.n ? nlohmann::ordered_json(m.mean) : nullptr;
  j["standard_error"] = m.n >= 2 ? nlohmann::ordered_json(m.error) : nullptr;
  j["replicas"] = m.n;
  return j;
}
}  // namespace

std::string replicas_csv(const std::vector<RunSummary>& replicas) {
  std::string out =
      "replica,seed,outlet_width_m,grains,status,flow_rate_kg_per_s,flow_rate_error_kg_per_s,steady_detected,"
      "steady_start_s,arch_free_fall_m,arch_contact_number_m,arch_velocity_m,instability\n";
  char line[512];
  for (const RunSummary& s : replicas) {
    std::snprintf(line, sizeof line, "%d,%llu,%.9g,%lld,%s,%.9g,%.3g,%d,%.6g,%.6g,%.6g,%.6g,", s.replica,
                  static_cast<unsigned long long>(s.seed), s.outlet_width, static_cast<long long>(s.grains),
                  replica_status(s), s.flow_rate.valid ? s.flow_rate.rate : std::nan(""),
                  s.flow_rate.valid ? s.flow_rate.uncertainty : std::nan(""), s.steady.found ? 1 : 0,
                  s.steady.found ? s.steady.start : std::nan(""), arch_height(s, "free_fall"),
                  arch_height(s, "contact_number"), arch_height(s, "velocity"));
    out += line;
    // The description has commas: quoted, with quotes doubled.
    if (s.unstable) {
      std::string q = "\"";
      for (char c : s.instability) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      out += q + "\"";
    }
    out += "\n";
  }
  return out;
}

std::string ensemble_json(const RunSummary& run, const std::vector<RunSummary>& replicas) {
  nlohmann::ordered_json j;
  j["sandglass_version"] = sandglass_version();
  // A run stopped by a signal holds the state up to then: its replicas did not reach the end time.
  const bool interrupted = std::any_of(replicas.begin(), replicas.end(),
                                       [](const RunSummary& s) { return s.interrupted; });
  j["status"] = interrupted ? "interrupted" : "completed";
  j["scene"] = run.scene;
  put_path(j, "scene_file", run.scene_file);
  if (!run.run_id.empty()) j["run_id"] = run.run_id;
  j["backend"] = run.backend;
  j["threads"] = run.threads;
  j["replicas"] = static_cast<int>(replicas.size());
  std::int64_t grains = 0;
  std::vector<int> unstable;
  for (const RunSummary& s : replicas) {
    grains += s.grains;
    if (s.unstable) unstable.push_back(s.replica);
  }
  j["grains"] = grains;
  j["steps"] = run.steps;
  j["dt_s"] = run.dt;
  j["simulated_time_s"] = run.simulated_time;
  j["wall_seconds"] = run.wall_seconds;
  j["step_seconds"] = run.step_seconds;
  j["particle_steps_per_second"] = run.particle_steps_per_second;
  j["neighbor_rebuilds"] = run.neighbor_rebuilds;
  j["unstable_replicas"] = unstable;
  // Groups of replicas that differ only in their seed: the ensemble statistics are over each group.
  std::map<std::pair<double, std::int64_t>, std::vector<const RunSummary*>> groups;
  for (const RunSummary& s : replicas) groups[{s.outlet_width, s.grains}].push_back(&s);
  auto& out = j["groups"];
  out = nlohmann::ordered_json::array();
  for (const auto& [key, members] : groups) {
    nlohmann::ordered_json g;
    g["outlet_width_m"] = key.first;
    g["grains"] = key.second;
    std::vector<int> index;
    std::vector<double> rate, steady_rate;
    int steady = 0;
    for (const RunSummary* s : members) {
      index.push_back(s->replica);
      if (s->unstable) continue;  // left out of the means
      if (s->flow_rate.valid) rate.push_back(s->flow_rate.rate);
      if (s->steady.found) ++steady, steady_rate.push_back(s->steady.rate.rate);
    }
    g["replica_indices"] = index;
    g["completed"] = static_cast<int>(members.size()) -
                     static_cast<int>(std::count_if(members.begin(), members.end(),
                                                    [](const RunSummary* s) { return s->unstable; }));
    g["steady_detected"] = steady;
    g["flow_rate_kg_per_s"] = mean_json(ensemble_mean(rate));
    g["steady_flow_rate_kg_per_s"] = mean_json(ensemble_mean(steady_rate));
    for (const char* d : kArchDefinitions) {
      std::vector<double> h;
      for (const RunSummary* s : members)
        if (!s->unstable && std::isfinite(arch_height(*s, d))) h.push_back(arch_height(*s, d));
      g["arch_height_m"][d] = mean_json(ensemble_mean(h));
    }
    out.push_back(g);
  }
  j["statistics"] = "mean ± standard error of the mean over the completed replicas of each group (the seed-to-seed "
                    "scatter); unstable replicas are left out";
  return json_file_text(j);
}

ReplicaRunOutput::ReplicaRunOutput(const std::string& dir, Simulation& sim, bool snapshots, bool resuming) : dir_(dir) {
  ensure_directory(dir_);
  for (int r = 0; r < sim.replica_count(); ++r)
    outputs_.push_back(std::make_unique<RunOutput>(dir_ + "/" + replica_dir_name(r), sim, snapshots, r, resuming));
}

std::vector<RunOutput*> ReplicaRunOutput::outputs() {
  std::vector<RunOutput*> out;
  for (auto& o : outputs_) out.push_back(o.get());
  return out;
}

void ReplicaRunOutput::write_final(const std::vector<RunSummary>& replicas) {
  OutputWrites writes;  // one file that cannot be written must not cost the others
  for (std::size_t r = 0; r < outputs_.size(); ++r)
    writes.attempt(outputs_[r]->dir(), [&] { outputs_[r]->write_final(replicas.at(r)); });
  writes.attempt(dir_ + "/replicas.csv",
                 [&] { write_file_atomically(dir_ + "/replicas.csv", replicas_csv(replicas)); });
  writes.attempt(dir_ + "/summary.json",
                 [&] { write_file_atomically(dir_ + "/summary.json", ensemble_json(replicas.at(0), replicas)); });
  writes.finish();
}

}  // namespace sg
