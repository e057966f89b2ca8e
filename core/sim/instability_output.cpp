#include "core/sim/instability_output.h"

#include <nlohmann/json.hpp>

#include "core/io/atomic_file.h"
#include "core/io/particles_csv.h"

namespace sg {

std::string instability_json(const InstabilityError& e, const Simulation& sim) {
  const HealthReport& r = e.report();
  nlohmann::json j;
  j["message"] = e.what();
  j["issue"] = health_issue_name(r.issue);
  j["issue_code"] = static_cast<int>(r.issue);
  j["step"] = r.step;
  j["time_s"] = r.time;
  j["grain_id"] = r.grain_id;
  j["other"] = r.other_id;  // partner grain id (grain-grain overlap) or wall index (wall checks)
  j["value"] = r.value;
  j["limit"] = r.limit;
  j["position_m"] = {r.position.x, r.position.y, r.position.z};
  j["energy_J"] = {{"kinetic", r.kinetic_energy}, {"budget", sim.health().energy_budget()}};
  j["last_good_step"] = e.last_good_step();
  j["last_good_time_s"] = e.last_good_time();
  j["scene"] = sim.scene().name;
  return j.dump(2) + "\n";
}

std::string write_instability(const std::string& dir, Simulation& sim, const InstabilityError& e) {
  const std::string csv = dir + "/particles_last_good.csv";
  write_particles_csv(csv, sim.backend().checkpoint_view());
  AtomicFile json(dir + "/instability.json");
  json.stream() << instability_json(e, sim);
  json.commit();
  return csv;
}

}  // namespace sg
