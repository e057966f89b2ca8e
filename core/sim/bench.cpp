#include "core/sim/bench.h"

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "core/io/json_text.h"

#include "core/scene/embedded_scene.h"
#include "core/scene/replicas.h"
#include "core/scene/scene_loader.h"
#include "core/sim/simulation.h"
#include "core/version.h"

namespace sg {

std::vector<BenchCase> standard_bench_cases(const std::function<std::string(const std::string&)>& scene_text,
                                            double scale) {
  auto steps = [scale](long n) { return std::max(10L, static_cast<long>(n * scale)); };
  std::vector<BenchCase> cases;
  BenchCase def;
  def.name = "hopper_default/discharging";
  def.scene_name = "hopper_default.toml";
  def.scene_text = embedded_default_scene();
  def.mode = BenchCase::Mode::AsScene;
  def.warmup_time = 0.6;  // settled (0.5 s) and 0.1 s into the discharge
  def.timed_steps = steps(20000);
  cases.push_back(def);
  for (const char* scene : {"wide_hopper_1m", "silo_1m"})
    for (auto mode : {BenchCase::Mode::Settled, BenchCase::Mode::Discharging}) {
      BenchCase c;
      c.name = std::string(scene) + (mode == BenchCase::Mode::Settled ? "/settled" : "/discharging");
      c.scene_name = std::string(scene) + ".toml";
      c.scene_text = scene_text(c.scene_name);
      c.mode = mode;
      c.warmup_steps = steps(2000);
      c.timed_steps = steps(2000);
      cases.push_back(c);
    }
  // The frictionless specialisation, on the silo at rest.
  BenchCase fl = cases[3];
  fl.name = "silo_1m/settled-frictionless";
  fl.frictionless = true;
  cases.push_back(fl);
  return cases;
}

std::vector<BenchCase> replica_bench_cases(const std::vector<int>& replicas, double scale) {
  const BenchCase def = standard_bench_cases([](const std::string&) { return std::string(); }, scale).at(0);
  std::vector<BenchCase> cases;
  for (int r : replicas) {
    BenchCase c = def;
    c.name = "hopper_default/discharging/replicas-" + std::to_string(r);
    c.replicas = r;
    cases.push_back(c);
  }
  return cases;
}

namespace {

// `text` with the line starting `key =` of section `[section]` replaced by `key = value`, or the line
// added at the section's top when absent, or the section with the line appended when that is absent.
std::string with_key(std::string text, const std::string& section, const std::string& key, const std::string& value) {
  const std::size_t at = text.find("[" + section + "]\n");
  if (at == std::string::npos) return text + "\n[" + section + "]\n" + key + " = " + value + "\n";
  const std::size_t body = at + section.size() + 3, end = text.find("\n[", body);
  const std::size_t line = text.find("\n" + key + " =", body - 1);
  if (line != std::string::npos && line < end) {
    const std::size_t eol = text.find('\n', line + 1);
    return text.replace(line + 1, eol - line - 1, key + " = " + value);
  }
  return text.insert(body, key + " = " + value + "\n");
}

}  // namespace

std::vector<BenchCase> specialisation_bench_cases(double scale, const std::string& wide_hopper_text) {
  const long warm = std::max(10L, static_cast<long>(2000 * scale)),
             timed = std::max(10L, static_cast<long>(3000 * scale));
  std::vector<BenchCase> cases;
  std::string scene_name = "hopper_default.toml";
  auto pair = [&](const std::string& name, const std::string& text, bool frictionless, bool rotation_off) {
    for (bool general : {false, true}) {
      BenchCase c;
      c.name = name + (general ? "/general-loop" : "/specialised");
      c.scene_name = scene_name;
      c.scene_text = text;
      c.mode = BenchCase::Mode::Settled;
      c.warmup_steps = warm;
      c.timed_steps = timed;
      c.frictionless = frictionless, c.rotation_off = rotation_off;
      c.general_loop = general;
      cases.push_back(c);
    }
  };
  // A dense start (a touching lattice, as the 1M-grain scenes), so that contacts act from the first step.
  const std::string dense = with_key(embedded_default_scene(), "hopper", "fill_spacing", "1.0");
  const std::string hopper = with_key(dense, "hopper", "fill_lattice", "\"staggered\"");
  pair("hopper_default", hopper, false, false);
  pair("hopper_default/frictionless", hopper, true, false);
  pair("hopper_default/rotation-off", hopper, false, true);
  // One row at y = W/2 (physics.dimensions = 2) of 1,000 grains, on the cubic lattice: a staggered one
  // would overlap within a single row.
  pair("hopper_2d_1000", with_key(with_key(dense, "physics", "dimensions", "2"), "grains", "count", "1000"), false,
       false);
  if (wide_hopper_text.empty()) return cases;
  // Sizes at which a GPU's kernels, not its launches, take the time: the 1M-grain wide hopper (a touching
  // bcc lattice), and in 2D 250 rows of its 1,000 grains on the cubic lattice.
  scene_name = "wide_hopper_1m.toml";
  pair("wide_hopper_1m", wide_hopper_text, false, false);
  pair("wide_hopper_1m/frictionless", wide_hopper_text, true, false);
  pair("wide_hopper_1m/rotation-off", wide_hopper_text, false, true);
  const std::string flat = with_key(wide_hopper_text, "hopper", "fill_lattice", "\"cubic\"");
  pair("wide_hopper_2d_250k", with_key(with_key(flat, "physics", "dimensions", "2"), "grains", "count", "250000"),
       false, false);
  return cases;
}

BenchRow run_bench_case(const BenchCase& c, const std::string& backend, const BackendOptions& options) {
  Scene scene = load_scene_string(c.scene_text, "<embedded " + c.scene_name + ">").scene;
  BackendOptions opt = options;
  opt.specialise = options.specialise && !c.general_loop;
  if (c.rotation_off) scene.rotation = false;
  // Settled: the outlet stays shut; discharging: it is open from the start.
  if (c.mode == BenchCase::Mode::Settled && scene.hopper) scene.hopper->settle_time = 1e9;
  if (c.mode == BenchCase::Mode::Discharging && scene.hopper) scene.hopper->settle_time = 0;
  scene.timeseries_every = 1e9;  // no samples inside the timed part
  if (c.frictionless) {
    for (auto& m : scene.materials) m.friction = 0;
    for (auto& mu : scene.pair_friction) mu = 0;
  }
  if (c.replicas > 1) set_replica_count(scene, c.replicas);
  Simulation sim(replica_scenes(scene), backend, opt);
  const double warm = c.mode == BenchCase::Mode::AsScene ? c.warmup_time : c.warmup_steps * scene.dt;
  sim.run_until(warm);
  const auto before = sim.backend().counters();
  const double dev0 = sim.backend().device_seconds();
  const double ps0 = sim.particle_steps();
  const double step0 = sim.step_seconds(), health0 = sim.health_seconds(), discharge0 = sim.discharge_seconds(),
               sample0 = sim.sample_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  sim.run_until(warm + c.timed_steps * scene.dt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  BenchRow r;
  r.scene = c.name;
  r.backend = sim.backend().name();
  r.precision = r.backend == "cuda-float" ? "float" : "double";
  r.device = compute_device_description(sim.backend());
  r.grains = static_cast<long long>(sim.backend().grain_count());
  r.replicas = sim.replica_count();
  r.steps = static_cast<long long>(sim.backend().counters().steps - before.steps);
  r.wall_seconds = wall;
  if (dev0 >= 0) r.device_seconds = sim.backend().device_seconds() - dev0;
  r.particle_steps_per_second = (sim.particle_steps() - ps0) / wall;
  r.neighbor_rebuilds = static_cast<long long>(sim.backend().counters().neighbor_rebuilds - before.neighbor_rebuilds);
  const ParticleView v = sim.backend().host_view();
  double contacts = 0;
  for (std::size_t i = 0; i < v.count; ++i) contacts += v.contacts[i];
  r.mean_contacts = v.count ? contacts / static_cast<double>(v.count) : 0.0;
  r.phases = sim.backend().phase_seconds();
  r.host = {{"backend advance", sim.step_seconds() - step0},
            {"stability checks", sim.health_seconds() - health0},
            {"discharge and recycling", sim.discharge_seconds() - discharge0},
            {"samples and fields", sim.sample_seconds() - sample0}};
  double known = 0;
  for (const auto& [name, seconds] : r.host) known += seconds;
  r.host.emplace_back("other", wall - known);
  return r;
}

std::string bench_table(const std::vector<BenchRow>& rows) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-42s %9s %-12s %-9s %7s %9s %9s %14s %9s %9s\n", "scene", "N", "backend",
                "precision", "steps", "wall s", "device s", "particle-st/s", "rebuilds", "contacts");
  out += line;
  for (const auto& r : rows) {
    // No device clock on the CPU backend: a dash, not the "unmeasured" sentinel.
    char device[32] = "-";
    if (r.device_seconds >= 0) std::snprintf(device, sizeof device, "%.3f", r.device_seconds);
    std::snprintf(line, sizeof line, "%-42s %9lld %-12s %-9s %7lld %9.3f %9s %14.4g %9lld %9.2f\n", r.scene.c_str(),
                  r.grains, r.backend.c_str(), r.precision.c_str(), r.steps, r.wall_seconds, device,
                  r.particle_steps_per_second, r.neighbor_rebuilds, r.mean_contacts);
    out += line;
    for (const auto& [phase, s] : r.phases) {
      std::snprintf(line, sizeof line, "    %-40s %9.3f s\n", phase.c_str(), s);
      out += line;
    }
    if (r.replicas > 1 && !r.host.empty()) {  // where a replica row's wall time goes on the host
      out += "    host:";
      for (const auto& [name, s] : r.host) {
        std::snprintf(line, sizeof line, " %s %.3f s;", name.c_str(), s);
        out += line;
      }
      out.back() = '\n';
    }
  }
  return out;
}

std::string bench_json(const std::vector<BenchRow>& rows, const std::string& device) {
  nlohmann::ordered_json j;
  j["sandglass_version"] = sandglass_version();
  j["device"] = device;
  for (const auto& r : rows) {
    nlohmann::ordered_json row;
    row["scene"] = r.scene, row["grains"] = r.grains, row["replicas"] = r.replicas, row["backend"] = r.backend,
    row["precision"] = r.precision;
    row["steps"] = r.steps, row["wall_seconds"] = r.wall_seconds;
    row["device_seconds"] = r.device_seconds >= 0 ? nlohmann::ordered_json(r.device_seconds) : nlohmann::ordered_json();
    row["particle_steps_per_second"] = r.particle_steps_per_second;
    row["neighbor_rebuilds"] = r.neighbor_rebuilds, row["mean_contacts_per_grain"] = r.mean_contacts;
    for (const auto& [phase, s] : r.phases) row["phase_seconds"][phase] = s;
    for (const auto& [name, s] : r.host) row["host_seconds"][name] = s;
    j["rows"].push_back(row);
  }
  return json_file_text(j);
}

}  // namespace sg
