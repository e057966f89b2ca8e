// `sandglass bench`: fixed scenes timed on a backend, one row each.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/backend/backend.h"

namespace sg {

struct BenchCase {
  std::string name;        // row label, e.g. "wide_hopper_1m/settled"
  std::string scene_name;  // file name, for messages
  std::string scene_text;  // the scene file's content
  enum class Mode { AsScene, Settled, Discharging } mode = Mode::AsScene;
  double warmup_time = 0;  // simulated seconds before timing (AsScene) …
  long warmup_steps = 0;   // … or steps (Settled, Discharging)
  long timed_steps = 0;
  bool frictionless = false;  // set μ = 0 everywhere (the specialised force loop runs)
  bool rotation_off = false;  // physics.rotation = false
  bool general_loop = false;  // BackendOptions::specialise = false: the general loop on the same scene
  int replicas = 1;           // replicas of the scene in one run (seeds seed + r)
};

struct BenchRow {
  std::string scene, backend, precision;
  std::string device;    // what it ran on (GPU name, or CPU model and cores)
  long long grains = 0;  // in all replicas
  int replicas = 1;
  long long steps = 0;
  double wall_seconds = 0;                             // timed part only, s
  double device_seconds = -1;                          // CUDA-event time of the timed part (−1 on the CPU), s
  double particle_steps_per_second = 0;                // Σ grains over timed steps / wall_seconds
  long long neighbor_rebuilds = 0;                     // during the timed part
  double mean_contacts = 0;                            // contacts per grain at the end
  std::vector<std::pair<std::string, double>> phases;  // SANDGLASS_PROFILE=1 on CUDA
  // Where the timed part's wall time went on the host: inside the backend's advance (launching and
  // waiting for the steps), stability checks, discharge and recycling, samples, the rest; s.
  std::vector<std::pair<std::string, double>> host;
};

// The standard cases: the default hopper (discharging with recycling), and the 1M-grain wide hopper
// and silo (assets/scenes/bench), settled-dense and discharging. `scale` multiplies the timed and
// warm-up steps of the 1M-grain cases (the CPU backend uses a small scale to finish in minutes).
// `scene_text(file name)` returns a scene file's content (the CLI reads the ones embedded in it).
std::vector<BenchCase> standard_bench_cases(const std::function<std::string(const std::string&)>& scene_text,
                                            double scale);

// `sandglass bench --specialisations`: the default hopper (3,000 grains, outlet closed, from a touching
// lattice) with friction, frictionless and with rotation off, and a one-row 2D hopper (1,000 grains),
// each run with the loop
// specialised for it and with the general loop (same scene, same steps), so that the ratio of the two
// rows is the speed-up of the specialisation alone. `scale` multiplies the steps. With the text of
// wide_hopper_1m.toml (the GPU's cases), the same pairs follow on its 1,000,000 grains (friction,
// frictionless, rotation off) and on a 2D version of it with 250,000 grains.
std::vector<BenchCase> specialisation_bench_cases(double scale, const std::string& wide_hopper_text = "");

// `sandglass bench --replicas R1,R2,...`: the default hopper discharging (as its standard row: 0.6 s of
// warm-up, then 20,000 steps × scale) as R replicas of seeds seed … seed + R − 1 in one run, for each R.
std::vector<BenchCase> replica_bench_cases(const std::vector<int>& replicas, double scale);

BenchRow run_bench_case(const BenchCase& c, const std::string& backend, const BackendOptions& opt);

std::string bench_table(const std::vector<BenchRow>& rows);
std::string bench_json(const std::vector<BenchRow>& rows, const std::string& device);

}  // namespace sg
