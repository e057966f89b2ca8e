#include "apps/sandglass/bench_command.h"

#include <omp.h>

#include <cstdio>
#include <stdexcept>

#include "apps/sandglass/cli_checks.h"
#include "apps/sandglass/embedded_files.h"
#include "core/io/atomic_file.h"
#include "core/sim/bench.h"

namespace sg::app {

void add_bench_options(CLI::App& cmd, BenchArgs& a) {
  cmd.add_option("--backend", a.backend, "cpu, cuda or auto (CUDA when a GPU is present)")
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
  cmd.add_option("--precision", a.precision, "CUDA backend: float (default) or double")
      ->check(CLI::IsMember({"float", "double"}));
  cmd.add_option("--json", a.json, "Also write the rows as JSON to this file");
  cmd.add_option("--threads", a.threads, "CPU threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd.add_option("--scale", a.scale, "Multiply the steps of each case (default 1 on a GPU, 0.01 on the CPU)")
      ->check(kPositive);
  cmd.add_option("--only", a.only, "Run only the cases whose name contains this text");
  cmd.add_flag("--specialisations", a.specialisations,
               "Time the specialised loops (frictionless, rotation off, 2D) against the general loop instead");
  cmd.add_option("--replicas", a.replicas,
                 "Time the default hopper discharging as R replicas in one run instead, for each R listed "
                 "(e.g. 1,16,64,256)")
      ->delimiter(',')
      ->check(CLI::Range(1, 65536))
      ->excludes("--specialisations");
}

int bench_command(const BenchArgs& a) {
  BackendOptions opt;
  opt.threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  opt.precision = a.precision;
  std::string why;
  const bool gpu = a.backend == "cuda" || (a.backend == "auto" && cuda_available(&why));
  // On the CPU the 1M-grain cases run 1 % of the GPU's steps, so that the table takes minutes.
  // The specialisation cases are 3,000 grains or fewer, full length on either; a GPU also runs them
  // on the 1M-grain wide hopper.
  const double scale = a.scale.value_or(gpu || a.specialisations || !a.replicas.empty() ? 1.0 : 0.01);
  auto text = [](const std::string& name) {
    const char* t = embedded_file(name);
    if (!t) throw std::runtime_error("bench: scene " + name + " is not embedded in this binary");
    return std::string(t);
  };
  std::vector<BenchRow> rows;
  std::string device;
  const std::vector<BenchCase> cases = !a.replicas.empty() ? replica_bench_cases(a.replicas, scale)
                                       : a.specialisations
                                           ? specialisation_bench_cases(scale, gpu ? text("wide_hopper_1m.toml") : "")
                                           : standard_bench_cases(text, scale);
  std::vector<const BenchCase*> selected;
  std::string names;
  for (const BenchCase& c : cases) {
    names += (names.empty() ? "" : ", ") + c.name;
    if (a.only.empty() || c.name.find(a.only) != std::string::npos) selected.push_back(&c);
  }
  if (selected.empty())
    throw std::invalid_argument("--only " + a.only + ": no bench case's name contains it; the cases" +
                                (a.specialisations ? " of --specialisations" : "") + " are " + names);
  for (const BenchCase* pc : selected) {
    const BenchCase& c = *pc;
    std::fprintf(stderr, "bench: %s ...\n", c.name.c_str());
    rows.push_back(run_bench_case(c, a.backend, opt));
    device = rows.back().device;
  }
  std::printf("device: %s\n%s", device.c_str(), bench_table(rows).c_str());
  if (!a.json.empty()) write_file_atomically(a.json, bench_json(rows, device));
  return 0;
}

}  // namespace sg::app
