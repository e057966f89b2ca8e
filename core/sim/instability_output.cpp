#include "core/sim/instability_output.h"

#include <nlohmann/json.hpp>

#include "core/io/json_text.h"

#include "core/io/atomic_file.h"
#include "core/io/particles_csv.h"

namespace sg {

std::string instability_json(const HealthReport& r, std::uint64_t last_good_step, double last_good_time,
                             const Simulation& sim, int replica) {
  nlohmann::ordered_json j;
  j["message"] = describe(r);
  j["issue"] = health_issue_name(r.issue);
  j["issue_code"] = static_cast<int>(r.issue);
  j["step"] = r.step;
  j["time_s"] = r.time;
  j["grain_id"] = r.grain_id;
  j["other"] = r.other_id;  // partner grain id (grain-grain overlap) or wall index (wall checks)
  j["value"] = r.value;
  j["limit"] = r.limit;
  j["position_m"] = {r.position.x, r.position.y, r.position.z};
  j["energy_J"] = {{"kinetic", r.kinetic_energy}, {"budget", sim.health(replica).energy_budget()}};
  j["last_good_step"] = last_good_step;
  j["last_good_time_s"] = last_good_time;
  j["scene"] = sim.scene(replica).name;
  if (sim.replica_count() > 1) {
    j["replica"] = replica;
    j["seed"] = sim.scene(replica).seed;
  }
  return json_file_text(j);
}

std::string instability_json(const InstabilityError& e, const Simulation& sim) {
  return instability_json(e.report(), e.last_good_step(), e.last_good_time(), sim, 0);
}

namespace {
std::string write_both(const std::string& dir, const ParticleView& last_good, const std::string& json) {
  const std::string csv = dir + "/particles_last_good.csv";
  write_particles_csv(csv, last_good);
  write_file_atomically(dir + "/instability.json", json);
  return csv;
}
}  // namespace

std::string write_instability(const std::string& dir, Simulation& sim, const InstabilityError& e) {
  return write_both(dir, sim.backend().checkpoint_view(), instability_json(e, sim));
}

std::string write_replica_instability(const std::string& dir, Simulation& sim, int r) {
  const ReplicaFailure& f = *sim.failure(r);
  return write_both(dir, sim.replica_view(r), instability_json(f.report, f.last_good_step, f.last_good_time, sim, r));
}

}  // namespace sg
