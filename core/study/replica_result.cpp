#include "core/study/replica_result.h"

#include <numeric>
#include <stdexcept>

#include "core/io/byte_stream.h"
#include "core/sim/simulation.h"

namespace sg {

namespace {

void put(ByteWriter& w, const FlowRateEstimate& e) {
  w.put(e.valid), w.put(e.rate), w.put(e.uncertainty), w.put(e.window_start), w.put(e.window_end), w.put(e.samples);
  w.put(e.blocks), w.put(e.note);
}
template <class T>
void put(ByteWriter& w, const T& v) {
  w.put(v);
}
void get(ByteReader& r, FlowRateEstimate& e) {
  r.get(e.valid), r.get(e.rate), r.get(e.uncertainty), r.get(e.window_start), r.get(e.window_end), r.get(e.samples);
  r.get(e.blocks), r.get(e.note);
}
template <class T>
void get(ByteReader& r, T& v) {
  r.get(v);
}

// One field list for both directions, so that the two cannot disagree.
template <class IO>
void summary_fields(IO&& io, RunSummary& s) {
  io(s.scene), io(s.scene_file), io(s.backend), io(s.seed), io(s.threads), io(s.grains), io(s.grains_final);
  io(s.steps), io(s.neighbor_rebuilds), io(s.dt), io(s.dt_over_rayleigh), io(s.rayleigh_time), io(s.contact_time);
  io(s.simulated_time), io(s.wall_seconds), io(s.step_seconds), io(s.particle_steps_per_second);
  io(s.discharged_grains), io(s.discharged_mass), io(s.outlet_open_time), io(s.flow_rate);
  io(s.steady.found), io(s.steady.start), io(s.steady.block), io(s.steady.rate), io(s.steady.first_half);
  io(s.steady.second_half), io(s.steady.drifting), io(s.steady.note);
  io(s.replica), io(s.replicas), io(s.outlet_width), io(s.unstable), io(s.instability);
}

}  // namespace

std::string pack_replica_results(const std::vector<ReplicaResult>& results) {
  ByteWriter w;
  w.put<std::uint64_t>(results.size());
  for (const ReplicaResult& r : results) {
    RunSummary s = r.summary;  // summary_fields takes it by reference for both directions
    summary_fields([&w](const auto& v) { put(w, v); }, s);
    w.put<std::uint64_t>(s.arch_heights.size());
    for (const auto& [name, h] : s.arch_heights) w.put(name), w.put(h);
    w.put<std::uint64_t>(s.warnings.size());
    for (const std::string& text : s.warnings) w.put(text);
    w.put(r.grains_in_hopper);
    w.put(r.fields != nullptr);
    if (!r.fields) continue;
    w.put(r.fields->snapshot_weight());
    w.put<std::uint64_t>(r.fields->sums().size());
    for (double v : r.fields->sums()) w.put(v);
  }
  return std::move(w.bytes());
}

std::vector<ReplicaResult> unpack_replica_results(const std::string& bytes, const std::vector<Scene>& scenes) {
  ByteReader in(bytes, "study: a rank's replica results");
  std::uint64_t n = 0;
  in.get(n);
  if (n != scenes.size())
    throw std::runtime_error("study: a rank sent " + std::to_string(n) + " replica results for " +
                             std::to_string(scenes.size()) + " replicas");
  std::vector<ReplicaResult> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    ReplicaResult& r = out[i];
    summary_fields([&in](auto& v) { get(in, v); }, r.summary);
    std::uint64_t count = 0;
    in.get(count);
    r.summary.arch_heights.resize(std::min<std::uint64_t>(count, bytes.size()));
    for (auto& [name, h] : r.summary.arch_heights) in.get(name), in.get(h);
    in.get(count);
    r.summary.warnings.resize(std::min<std::uint64_t>(count, bytes.size()));
    for (std::string& text : r.summary.warnings) in.get(text);
    in.get(r.grains_in_hopper);
    bool has_fields = false;
    in.get(has_fields);
    if (!has_fields) continue;
    const Scene& s = scenes[i];
    r.fields = std::make_unique<FieldAccumulator>(statistics_grid(s), s.gravity, s.statistics.epsilons);
    double weight = 0;
    in.get(weight);
    in.get(count);
    if (count != r.fields->sums().size())
      throw std::runtime_error("study: replica " + std::to_string(r.summary.replica) + " sent " +
                               std::to_string(count) + " field sums for a grid of " +
                               std::to_string(r.fields->sums().size()));
    std::vector<double> sums(count);
    for (double& v : sums) in.get(v);
    r.fields->add_sums(sums, weight);
  }
  if (!in.done()) throw std::runtime_error("study: a rank's replica results hold more bytes than its replicas");
  return out;
}

std::vector<std::size_t> split_by_weight(const std::vector<std::int64_t>& weights, int parts) {
  if (parts < 1) throw std::invalid_argument("split_by_weight: parts < 1");
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<std::size_t> offsets(parts + 1, weights.size());
  offsets[0] = 0;
  // Part p ends at the first item whose cumulative weight reaches (p + 1)/parts of the total, or one
  // item sooner where that lands nearer; every part starts where the one before ended.
  double cumulative = 0;
  std::size_t i = 0;
  for (int p = 0; p + 1 < parts; ++p) {
    const double target = total * (p + 1) / parts;
    while (i < weights.size() && cumulative + weights[i] / 2.0 <= target) cumulative += weights[i++];
    offsets[p + 1] = i;
  }
  return offsets;
}

}  // namespace sg
